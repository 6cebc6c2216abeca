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

Precision parse_precision(const std::string& text) {
  if (text == "float") return Precision::kFloat;
  if (text == "double") return Precision::kDouble;
  throw Error("--precision must be float or double, not '" + text + "'", ErrorKind::kUsage);
}

namespace {

template <typename Kernel>
class CpuWalker : public Walker {
 public:
  CpuWalker(const PackedMesh& mesh, unsigned threads, const char* precision_name,
            GeodesicModel model)
      : bases_(kernel_bases<Kernel>(mesh)),
        smooth_(model == GeodesicModel::kFlat ? std::vector<typename Kernel::sm_tet_smooth>{}
                                              : kernel_smooth<Kernel>(mesh)),
        model_(model),
        face_boundary_(mesh.face_boundary),
        threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())),
        precision_name_(precision_name) {}

  std::vector<RayHit> walk(const std::vector<RayStart>& rays, int32_t max_steps,
                           const ProgressCallback& progress) override {
    std::vector<RayHit> hits(rays.size());
    const int32_t base_count = static_cast<int32_t>(bases_.size());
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
        for (size_t n = first; n < last; ++n) {
          const auto start = to_kernel_start<Kernel>(rays[n]);
          const auto hit =
              model_ == GeodesicModel::kFlat
                  ? Kernel::sm_walk_ray(bases_.data(), face_boundary_.data(), base_count, start,
                                        max_steps)
                  : Kernel::sm_walk_ray_model(bases_.data(), smooth_.data(), face_boundary_.data(),
                                              base_count, start, max_steps, kernel_model(model_));
          hits[n] = from_kernel_hit(hit);
        }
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
  std::vector<typename Kernel::sm_base> bases_;
  std::vector<typename Kernel::sm_tet_smooth> smooth_;  // empty for the flat model
  GeodesicModel model_;
  std::vector<int32_t> face_boundary_;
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

TracedPath trace_path(const PackedMesh& mesh, const RayStart& ray, int32_t max_steps,
                      GeodesicModel geodesics) {
  using K = KernelDouble;
  const std::vector<K::sm_base> bases = kernel_bases<K>(mesh);
  const std::vector<K::sm_tet_smooth> smooth =
      geodesics == GeodesicModel::kFlat ? std::vector<K::sm_tet_smooth>{} : kernel_smooth<K>(mesh);
  TracedPath path;
  K::sm_ray state;
  K::sm_ray_init(&state, to_kernel_start<K>(ray), static_cast<int32_t>(bases.size()));
  auto record = [&] {
    path.points.push_back({state.base, {state.pos.u, state.pos.v, state.pos.w}, state.length});
  };
  record();
  while (state.status == SM_STATUS_RUNNING) {
    if (state.steps >= max_steps) {
      state.status = SM_STATUS_MAX_STEPS;
      break;
    }
    if (geodesics == GeodesicModel::kFlat)
      K::sm_walk_step(bases.data(), mesh.face_boundary.data(), &state);
    else
      K::sm_walk_step_smooth(bases.data(), smooth.data(), mesh.face_boundary.data(), &state,
                             kernel_model(geodesics));
    if (state.status != SM_STATUS_DEGENERATE) record();
  }
  path.hit = from_kernel_hit(K::sm_ray_result(&state));
  return path;
}

}  // namespace spacemesh
