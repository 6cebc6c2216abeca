// Google Benchmark micro-benchmarks of the walk kernel's pieces: the exit selection, the passage
// into the neighbouring tet, a whole walk step, and the base computation (pack_bases).
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <vector>

#include "simd_walk.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "walk_compact_host.h"
#include "walk_host.h"
#include "walk_lanes_host.h"

// The division-based selection and passage (bench/micro/dividing_walk.h), as the baseline of the
// division-free kernel.
namespace baseline_double {
#define SM_REAL double
#include "walk.h"
// after walk.h, whose types and frame turns it uses
#include "dividing_walk.h"
#undef SM_REAL
}  // namespace baseline_double
namespace baseline_float {
#define SM_REAL float
#include "walk.h"
// after walk.h, whose types and frame turns it uses
#include "dividing_walk.h"
#undef SM_REAL
}  // namespace baseline_float

// The straightforward smooth-quadratic step (the kernel's before its cost work), as the baseline
// of the Model*Quadratic rows.
#define SM_INSTANCE_HEADER "walk_smooth_quadratic_reference.h"
#include "walk_instances.h"
#undef SM_INSTANCE_HEADER

namespace {

namespace kd = spacemesh::kernel_double;
namespace kf = spacemesh::kernel_float;
namespace bd = baseline_double;
namespace bf = baseline_float;

// One mesh for all benchmarks: the default-resolution black hole (~12k tets), built once.
const spacemesh::GenerateResult& mesh() {
  static const spacemesh::GenerateResult m = [] {
    spacemesh::SpaceSpec spec;
    spec.space = "blackhole";
    spec.resolution.max_edge = 3.5;
    spacemesh::GenerateOptions o;
    o.quiet = true;
    o.run_checks = false;
    return spacemesh::generate_space(spec, o);
  }();
  return m;
}
const spacemesh::PackedMesh& packed() {
  static const spacemesh::PackedMesh p = spacemesh::pack_bases(mesh().mesh);
  return p;
}

template <typename Base>
std::vector<Base> kernel_bases() {
  return spacemesh::make_kernel_bases<Base>(packed().bases);
}

// Random interior positions and directions: what the selection sees in the middle of a walk.
template <typename Vec>
void random_states(std::vector<Vec>& p, std::vector<Vec>& d, size_t n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  for (size_t k = 0; k < n; ++k) {
    double a = u(rng), b = u(rng), c = u(rng);
    while (a + b + c > 1) a = u(rng), b = u(rng), c = u(rng);
    p.push_back({static_cast<decltype(Vec{}.u)>(a), static_cast<decltype(Vec{}.u)>(b),
                 static_cast<decltype(Vec{}.u)>(c)});
    d.push_back({static_cast<decltype(Vec{}.u)>(s(rng)), static_cast<decltype(Vec{}.u)>(s(rng)),
                 static_cast<decltype(Vec{}.u)>(s(rng))});
  }
}

// The exit selection on random interior states, for one instance of walk.h.
template <typename Vec, typename Real, typename Select>
void select_benchmark(benchmark::State& state, const Select& select) {
  std::vector<Vec> p, d;
  random_states(p, d, 4096);
  size_t k = 0;
  for (auto _ : state) {
    Real t;
    benchmark::DoNotOptimize(select(p[k], d[k], &t));
    benchmark::DoNotOptimize(t);
    k = (k + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_SelectExitDouble(benchmark::State& s) {
  select_benchmark<kd::sm_vec3, double>(
      s, [](auto p, auto d, double* t) { return kd::sm_select_exit(p, d, t); });
}
void BM_SelectExitFloat(benchmark::State& s) {
  select_benchmark<kf::sm_vec3, float>(
      s, [](auto p, auto d, float* t) { return kf::sm_select_exit(p, d, t); });
}
void BM_SelectExitDoubleDividingBaseline(benchmark::State& s) {
  select_benchmark<bd::sm_vec3, double>(
      s, [](auto p, auto d, double* t) { return bd::sm_select_exit_dividing(p, d, t); });
}
BENCHMARK(BM_SelectExitDouble);
BENCHMARK(BM_SelectExitFloat);
BENCHMARK(BM_SelectExitDoubleDividingBaseline);

// The passage: a direction through a shared face into the neighbour's base frame.
template <typename Base, typename Vec, typename Passage, typename PositionPassage>
void passage_benchmark(benchmark::State& state, const Passage& passage,
                       const PositionPassage& position_passage) {
  const std::vector<Base> bases = kernel_bases<Base>();
  std::vector<int32_t> inner;
  for (size_t n = 0; n < bases.size(); ++n)
    if (bases[n].cpair >= 0) inner.push_back(static_cast<int32_t>(n));
  std::vector<Vec> p, d;
  random_states(p, d, 4096);
  size_t k = 0;
  for (auto _ : state) {
    const Base& b = bases[inner[k % inner.size()]];
    benchmark::DoNotOptimize(passage(&b, &bases[b.cpair], d[k & 4095]));
    benchmark::DoNotOptimize(position_passage(p[k & 4095]));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_PassageDouble(benchmark::State& s) {
  passage_benchmark<kd::sm_base, kd::sm_vec3>(
      s, [](auto* a, auto* b, auto d) { return kd::sm_direction_passage(a, b, d); },
      [](auto p) { return kd::sm_position_passage(p); });
}
void BM_PassageDoubleDividingBaseline(benchmark::State& s) {
  passage_benchmark<bd::sm_base, bd::sm_vec3>(
      s, [](auto* a, auto* b, auto d) { return bd::sm_direction_passage_dividing(a, b, d); },
      [](auto p) { return bd::sm_position_passage(p); });
}
BENCHMARK(BM_PassageDouble);
BENCHMARK(BM_PassageDoubleDividingBaseline);

// The rays of a benchmark in one instance's start struct (every harness below walks these).
template <typename Start>
std::vector<Start> kernel_starts(const std::vector<spacemesh::RayStart>& rays) {
  std::vector<Start> out;
  out.reserve(rays.size());
  for (const spacemesh::RayStart& r : rays) out.push_back(spacemesh::make_kernel_start<Start>(r));
  return out;
}

// Walks the rays one per iteration, in turn, counting items per face crossing.
template <typename Start, typename Walk>
void rays_benchmark(benchmark::State& state, const std::vector<spacemesh::RayStart>& rays,
                    const Walk& walk_ray) {
  const std::vector<Start> starts = kernel_starts<Start>(rays);
  int64_t crossings = 0;
  size_t k = 0;
  for (auto _ : state) {
    crossings += walk_ray(starts[k]).crossings;
    k = k + 1 == starts.size() ? 0 : k + 1;
  }
  state.SetItemsProcessed(crossings);
  state.counters["crossings/ray"] =
      benchmark::Counter(static_cast<double>(crossings) / static_cast<double>(state.iterations()));
}

// Whole walks on the mesh, counted per face crossing (selection + frame turns + passage).
template <typename Base, typename Start, typename Walk>
void walk_benchmark(benchmark::State& state, const Walk& walk_ray) {
  const std::vector<Base> bases = kernel_bases<Base>();
  const spacemesh::PointLocator locator(packed());
  spacemesh::CameraSpec c;
  c.eye = {0, -8, 0.5};
  c.look = {0, 1, 0};
  c.width = 64;
  c.height = 36;
  c.fov_degrees = 90;
  const spacemesh::Camera camera(packed(), locator, c);
  rays_benchmark<Start>(state, camera.all_rays(), [&](const Start& s) {
    return walk_ray(bases.data(), packed().face_boundary.data(), static_cast<int32_t>(bases.size()),
                    s, 100000);
  });
}

// One walk function of one instance, as a callable (the four namespaces share no type).
#define SPACEMESH_WALK_BENCHMARK(NAME, NS, WALK)                                   \
  void NAME(benchmark::State& s) {                                                 \
    walk_benchmark<NS::sm_base, NS::sm_ray_start>(                                 \
        s, [](const auto* b, const int32_t* f, int32_t n, auto start, int32_t m) { \
          return NS::WALK(b, f, n, start, m);                                      \
        });                                                                        \
  }                                                                                \
  BENCHMARK(NAME);
SPACEMESH_WALK_BENCHMARK(BM_WalkRayDoubleDividingBaseline, bd, sm_walk_ray_dividing)
SPACEMESH_WALK_BENCHMARK(BM_WalkRayFloatDividingBaseline, bf, sm_walk_ray_dividing)
SPACEMESH_WALK_BENCHMARK(BM_WalkRayDouble, kd, sm_walk_ray)
SPACEMESH_WALK_BENCHMARK(BM_WalkRayFloat, kf, sm_walk_ray)
#undef SPACEMESH_WALK_BENCHMARK

// The compact layout (walk_compact.h, one 40 B / 64 B record per tet, frames derived on the fly)
// against the twelve-record layout on the same rays, on the in-cache black hole above and on the
// bench's ~122k-tet wormhole (58 MB of float records, 4.9 MB compact).
const spacemesh::PackedMesh& wormhole_packed() {
  static const spacemesh::PackedMesh p = [] {
    spacemesh::SpaceSpec spec;
    spec.space = "wormhole";
    spec.resolution.max_edge = 1.7;
    spacemesh::GenerateOptions o;
    o.quiet = true;
    o.run_checks = false;
    return spacemesh::pack_bases(spacemesh::generate_space(spec, o).mesh);
  }();
  return p;
}

// The registry's view of the space (as the speed bench's frames), 160x90 rays in scanline order.
std::vector<spacemesh::RayStart> view_rays(const spacemesh::PackedMesh& mesh, const char* space) {
  const spacemesh::PointLocator locator(mesh);
  const spacemesh::ViewPoint& view = *spacemesh::space_info(space).view;
  spacemesh::CameraSpec c;
  c.eye = view.eye;
  c.look = view.look;
  c.up = view.up;
  c.fov_degrees = view.fov_degrees;
  c.width = 160;
  c.height = 90;
  return spacemesh::Camera(mesh, locator, c).all_rays();
}

template <typename Start, typename Walk>
void layout_benchmark(benchmark::State& state, const spacemesh::PackedMesh& mesh, const char* space,
                      const Walk& walk_ray) {
  rays_benchmark<Start>(state, view_rays(mesh, space), walk_ray);
}

#define SPACEMESH_LAYOUT_BENCHMARK(NAME, NS, MESH, EYE)                                      \
  void NAME##Records(benchmark::State& s) {                                                  \
    const auto& m = MESH;                                                                    \
    const auto bases = spacemesh::make_kernel_bases<NS::sm_base>(m.bases);                   \
    const auto n = static_cast<int32_t>(bases.size());                                       \
    layout_benchmark<NS::sm_ray_start>(s, m, EYE, [&](NS::sm_ray_start start) {              \
      return NS::sm_walk_ray(bases.data(), m.face_boundary.data(), n, start, 100000);        \
    });                                                                                      \
  }                                                                                          \
  void NAME##Compact(benchmark::State& s) {                                                  \
    const auto& m = MESH;                                                                    \
    const auto tets = spacemesh::make_compact_tets<NS::sm_tet_compact>(m.bases);             \
    const auto n = static_cast<int32_t>(m.bases.size());                                     \
    layout_benchmark<NS::sm_ray_start>(s, m, EYE, [&](NS::sm_ray_start start) {              \
      return NS::sm_walk_ray_compact(tets.data(), m.face_boundary.data(), n, start, 100000); \
    });                                                                                      \
  }                                                                                          \
  BENCHMARK(NAME##Records);                                                                  \
  BENCHMARK(NAME##Compact);
SPACEMESH_LAYOUT_BENCHMARK(BM_LayoutBlackholeFloat, kf, packed(), "blackhole")
SPACEMESH_LAYOUT_BENCHMARK(BM_LayoutWormholeFloat, kf, wormhole_packed(), "wormhole")
SPACEMESH_LAYOUT_BENCHMARK(BM_LayoutWormholeDouble, kd, wormhole_packed(), "wormhole")
#undef SPACEMESH_LAYOUT_BENCHMARK

// The geodesic models' cost against the flat walk on the same rays (the target: smooth
// crossings/s at least 0.6 of flat's): the black hole and the wormhole views above, the kernel's
// step called directly, one thread. Run with --benchmark_enable_random_interleaving=true and
// repetitions, and compare the Model*Flat and Model*Quadratic rows of one run.
template <typename Base, typename Smooth, typename Quadratic>
struct ModelRecords {
  std::vector<Base> bases;
  std::vector<Smooth> smooth;
  std::vector<Quadratic> quadratic;
  explicit ModelRecords(const spacemesh::PackedMesh& m)
      : bases(spacemesh::make_kernel_bases<Base>(m.bases)),
        smooth(spacemesh::make_kernel_smooth<Smooth>(spacemesh::smooth_tets(m))) {
    bool thread_safe = true;
    const spacemesh::ChartNormal normal = spacemesh::exact_chart_normal(m, &thread_safe);
    quadratic = spacemesh::make_kernel_smooth_quadratic<Quadratic>(
        spacemesh::smooth_quadratic_tets(m, normal, thread_safe));
  }
};

// The model code of the straightforward quadratic step (walk_smooth_quadratic_reference.h).
constexpr int32_t kQuadraticReference = -1;

// NAME##Flat, NAME##Smooth (linear normals), NAME##Quadratic and NAME##QuadraticReference on one
// mesh in one precision.
#define SPACEMESH_MODEL_BENCHMARK(NAME, NS, MESH, SPACE)                                         \
  const ModelRecords<NS::sm_base, NS::sm_tet_smooth, NS::sm_tet_smooth_quadratic>&               \
      NAME##Records() {                                                                          \
    static const ModelRecords<NS::sm_base, NS::sm_tet_smooth, NS::sm_tet_smooth_quadratic> r(    \
        MESH);                                                                                   \
    return r;                                                                                    \
  }                                                                                              \
  void NAME##Run(benchmark::State& s, int32_t model) {                                           \
    const auto& r = NAME##Records();                                                             \
    const auto& m = MESH;                                                                        \
    const auto n = static_cast<int32_t>(r.bases.size());                                         \
    layout_benchmark<NS::sm_ray_start>(s, m, SPACE, [&](NS::sm_ray_start start) {                \
      if (model != SM_GEODESIC_SMOOTH_QUADRATIC && model != kQuadraticReference)                 \
        return NS::sm_walk_ray_model(r.bases.data(), r.smooth.data(), m.face_boundary.data(), n, \
                                     start, 100000, model);                                      \
      NS::sm_ray ray;                                                                            \
      NS::sm_ray_init(&ray, start, n);                                                           \
      while (NS::sm_walk_continues(&ray, 100000)) {                                              \
        if (model == kQuadraticReference)                                                        \
          NS::sm_reference_step_quadratic(r.bases.data(), r.quadratic.data(),                    \
                                          m.face_boundary.data(), &ray);                         \
        else                                                                                     \
          NS::sm_walk_step_smooth_quadratic(r.bases.data(), r.quadratic.data(),                  \
                                            m.face_boundary.data(), &ray);                       \
      }                                                                                          \
      return NS::sm_ray_result(&ray);                                                            \
    });                                                                                          \
  }                                                                                              \
  void NAME##Flat(benchmark::State& s) {                                                         \
    NAME##Run(s, SM_GEODESIC_FLAT);                                                              \
  }                                                                                              \
  void NAME##Smooth(benchmark::State& s) {                                                       \
    NAME##Run(s, SM_GEODESIC_SMOOTH);                                                            \
  }                                                                                              \
  void NAME##Quadratic(benchmark::State& s) {                                                    \
    NAME##Run(s, SM_GEODESIC_SMOOTH_QUADRATIC);                                                  \
  }                                                                                              \
  void NAME##QuadraticReference(benchmark::State& s) {                                           \
    NAME##Run(s, kQuadraticReference);                                                           \
  }                                                                                              \
  BENCHMARK(NAME##Flat);                                                                         \
  BENCHMARK(NAME##Smooth);                                                                       \
  BENCHMARK(NAME##Quadratic);                                                                    \
  BENCHMARK(NAME##QuadraticReference);
SPACEMESH_MODEL_BENCHMARK(BM_ModelBlackholeDouble, kd, packed(), "blackhole")
SPACEMESH_MODEL_BENCHMARK(BM_ModelBlackholeFloat, kf, packed(), "blackhole")
SPACEMESH_MODEL_BENCHMARK(BM_ModelWormholeDouble, kd, wormhole_packed(), "wormhole")
SPACEMESH_MODEL_BENCHMARK(BM_ModelWormholeFloat, kf, wormhole_packed(), "wormhole")
#undef SPACEMESH_MODEL_BENCHMARK

// The lane-group flat walk (walk_lanes.h: W rays in structure-of-arrays form, one loop over the
// lanes per phase of a step, lanes refilled from the ray queue) against the scalar walk on the
// same rays, the double records: at the project's flags (the host instance), and at an explicit
// SIMD target, where the scalar walk and the lanes come from one object built for that target
// (tracer/src/simd_walk.cpp, the CPU walker's). Each iteration walks the whole view; before timing,
// every variant's hits are compared with the host's scalar walk field by field, and a variant that
// differs in any bit is reported as an error instead of a time.
enum class LanesBuild { kProject, kAvx2, kAvx512 };

void lanes_benchmark(benchmark::State& state, const spacemesh::PackedMesh& (*mesh_of)(),
                     const char* space, LanesBuild build, int lanes) {
  const spacemesh::PackedMesh& mesh = mesh_of();
  const std::vector<kd::sm_base> bases = spacemesh::make_kernel_bases<kd::sm_base>(mesh.bases);
  const std::vector<kd::sm_ray_start> starts =
      kernel_starts<kd::sm_ray_start>(view_rays(mesh, space));
  const auto base_count = static_cast<int32_t>(bases.size());
  const auto count = static_cast<int32_t>(starts.size());
  const int32_t* fb = mesh.face_boundary.data();
  constexpr int32_t kMaxSteps = 100000;
  const spacemesh::simd_walk::WalkFunction target =
      build == LanesBuild::kAvx2     ? spacemesh::simd_walk::target_function("avx2")
      : build == LanesBuild::kAvx512 ? spacemesh::simd_walk::target_function("avx512")
                                     : nullptr;
  if (build != LanesBuild::kProject && !target) {
    state.SkipWithError("this CPU (or build) lacks the SIMD target");
    return;
  }
  auto walk = [&](kd::sm_ray_hit* hits) {
    if (target)
      target(bases.data(), fb, base_count, starts.data(), hits, count, kMaxSteps, lanes);
    else if (lanes == 2)
      kd::sm_walk_rays_lanes<2>(bases.data(), fb, base_count, starts.data(), hits, count,
                                kMaxSteps);
    else if (lanes == 4)
      kd::sm_walk_rays_lanes<4>(bases.data(), fb, base_count, starts.data(), hits, count,
                                kMaxSteps);
    else if (lanes == 8)
      kd::sm_walk_rays_lanes<8>(bases.data(), fb, base_count, starts.data(), hits, count,
                                kMaxSteps);
    else
      for (int32_t n = 0; n < count; ++n)
        hits[n] = kd::sm_walk_ray(bases.data(), fb, base_count, starts[n], kMaxSteps);
  };
  std::vector<kd::sm_ray_hit> expected(starts.size()), hits(starts.size());
  for (int32_t n = 0; n < count; ++n)
    expected[n] = kd::sm_walk_ray(bases.data(), fb, base_count, starts[n], kMaxSteps);
  walk(hits.data());
  int64_t crossings = 0;
  for (size_t n = 0; n < hits.size(); ++n) {
    if (std::memcmp(&hits[n], &expected[n], sizeof(kd::sm_ray_hit)) != 0) {
      state.SkipWithError("the hits differ from the scalar walk's");
      return;
    }
    crossings += hits[n].crossings;
  }
  for (auto _ : state) {
    walk(hits.data());
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(crossings * state.iterations());
  state.counters["rays"] = static_cast<double>(count);
}
#define SPACEMESH_LANES_BENCHMARK(NAME, MESH, SPACE)                                           \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Scalar, MESH, SPACE, LanesBuild::kProject, 1);      \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Lanes2, MESH, SPACE, LanesBuild::kProject, 2);      \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Lanes4, MESH, SPACE, LanesBuild::kProject, 4);      \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Lanes8, MESH, SPACE, LanesBuild::kProject, 8);      \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx2Scalar, MESH, SPACE, LanesBuild::kAvx2, 1);     \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx2Lanes2, MESH, SPACE, LanesBuild::kAvx2, 2);     \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx2Lanes4, MESH, SPACE, LanesBuild::kAvx2, 4);     \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx2Lanes8, MESH, SPACE, LanesBuild::kAvx2, 8);     \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx512Scalar, MESH, SPACE, LanesBuild::kAvx512, 1); \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx512Lanes4, MESH, SPACE, LanesBuild::kAvx512, 4); \
  BENCHMARK_CAPTURE(lanes_benchmark, NAME##Avx512Lanes8, MESH, SPACE, LanesBuild::kAvx512, 8);
SPACEMESH_LANES_BENCHMARK(BlackholeDouble, &packed, "blackhole")
SPACEMESH_LANES_BENCHMARK(WormholeDouble, &wormhole_packed, "wormhole")
#undef SPACEMESH_LANES_BENCHMARK

// The base computation: 12 frames per tet from R^4 edge lengths, plus the cpair links.
void BM_PackBases(benchmark::State& state) {
  const spacemesh::SpaceMesh& m = mesh().mesh;
  for (auto _ : state) benchmark::DoNotOptimize(spacemesh::pack_bases(m));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m.tet_count()));
  state.SetLabel(std::to_string(m.tet_count()) + " tets");
}
BENCHMARK(BM_PackBases)->Unit(benchmark::kMillisecond)->UseRealTime();  // it runs on all cores

}  // namespace

BENCHMARK_MAIN();
