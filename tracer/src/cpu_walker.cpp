// The CPU reference: the shared walk kernel compiled as C++, run on all cores.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>

#include "kernel_buffers.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

const char* ray_status_name(RayStatus status) {
  switch (status) {
    case RayStatus::kBoundary:
      return "boundary";
    case RayStatus::kMaxSteps:
      return "max_steps";
    case RayStatus::kDegenerate:
      return "degenerate";
    case RayStatus::kOutside:
      return "outside";
  }
  return "degenerate";
}

namespace {

template <typename Kernel>
class CpuWalker : public Walker {
 public:
  CpuWalker(const PackedMesh& mesh, unsigned threads, const char* precision_name,
            GeodesicModel model)
      : mesh_(mesh, model),
        model_(model),
        threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())),
        precision_name_(precision_name) {}

  std::vector<RayHit> walk(const std::vector<RayStart>& rays, int32_t max_steps,
                           const ProgressCallback& progress) override {
    std::vector<RayHit> hits(rays.size());
    WalkOptions options;
    options.max_steps = max_steps;
    options.geodesics = model_;
    // Rays are handed out in chunks from a shared counter so that threads which draw short rays
    // pick up more work.
    constexpr size_t kChunk = 256;
    std::atomic<size_t> next_chunk{0};
    std::atomic<size_t> done{0};
    auto worker = [&](bool reports) {
      for (;;) {
        const size_t first = next_chunk.fetch_add(kChunk);
        if (first >= rays.size()) break;
        const size_t last = std::min(rays.size(), first + kChunk);
        for (size_t n = first; n < last; ++n) hits[n] = walk_ray(mesh_, rays[n], options);
        const size_t now = done.fetch_add(last - first) + (last - first);
        if (reports && progress) progress(now, rays.size());
      }
    };
    const unsigned count = static_cast<unsigned>(
        std::min<size_t>(threads_, std::max<size_t>(1, rays.size() / kChunk)));
    std::vector<std::thread> pool;
    for (unsigned n = 1; n < count; ++n) pool.emplace_back(worker, false);
    worker(true);
    for (std::thread& t : pool) t.join();
    if (progress) progress(rays.size(), rays.size());
    return hits;
  }

  std::string description() const override {
    return std::string("CPU reference (") + precision_name_ + ", " + std::to_string(threads_) +
           " threads" + model_suffix(model_) + ")";
  }

 private:
  KernelMesh<Kernel> mesh_;  // with the smooth records when model_ is not flat
  GeodesicModel model_;
  unsigned threads_;
  const char* precision_name_;
};

}  // namespace

std::unique_ptr<Walker> make_cpu_walker(const PackedMesh& mesh, Precision precision,
                                        unsigned threads, GeodesicModel geodesics) {
  if (precision == Precision::kFloat)
    return std::make_unique<CpuWalker<KernelFloat>>(mesh, threads, "float", geodesics);
  return std::make_unique<CpuWalker<KernelDouble>>(mesh, threads, "double", geodesics);
}

TangentDirection tangent_direction(const PackedMesh& mesh, int32_t base,
                                   const std::array<double, 3>& direction) {
  return tangent_direction_in(mesh, base, direction);
}

TracedPath trace_path(const PackedMesh& mesh, const RayStart& ray, int32_t max_steps,
                      GeodesicModel geodesics) {
  const KernelMesh<KernelDouble> kernel_mesh(mesh, geodesics);
  WalkOptions options;
  options.max_steps = max_steps;
  options.geodesics = geodesics;
  TracedPath path;
  path.points.push_back({ray.base, ray.position, 0.0});
  path.hit = walk_ray(kernel_mesh, ray, options,
                      [&path](const PathPoint& point) { path.points.push_back(point); });
  return path;
}

}  // namespace spacemesh
