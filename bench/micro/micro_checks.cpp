// Google Benchmark of `check_mesh`, the validity checks of `spacemesh check`, on a black hole of
// about 95k tets (the size the checks' 2e6 tets/s target is quoted for). Items are tets.
#include <benchmark/benchmark.h>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/spaces.h"

namespace {

const spacemesh::SpaceMesh& checks_mesh() {
  static const spacemesh::SpaceMesh m = [] {
    spacemesh::SpaceSpec spec;
    spec.space = "blackhole";
    spec.resolution.max_edge = 1.25;
    spacemesh::GenerateOptions o;
    o.quiet = true;
    o.run_checks = false;
    return spacemesh::generate_space(spec, o).mesh;
  }();
  return m;
}

void BM_CheckMesh(benchmark::State& state) {
  const spacemesh::SpaceMesh& m = checks_mesh();
  for (auto _ : state) {
    const spacemesh::CheckReport report = spacemesh::check_mesh(m);
    if (!report.passed()) state.SkipWithError("the benchmark mesh fails its checks");
    benchmark::DoNotOptimize(report.results.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m.tets.size()));
}
BENCHMARK(BM_CheckMesh)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
