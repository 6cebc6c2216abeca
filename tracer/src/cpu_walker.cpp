// The CPU reference: the shared walk kernel compiled as C++, run on all cores.
#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "kernel_buffers.h"
#include "simd_walk.h"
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
    case RayStatus::kObject:
      return "object";
    case RayStatus::kLength:
      return "length";
  }
  return "degenerate";
}

const char* walk_layout_name(WalkLayout layout) {
  return layout == WalkLayout::kCompact ? "compact" : "bases";
}

WalkLayout parse_walk_layout(const std::string& text) {
  if (text == "bases") return WalkLayout::kBases;
  if (text == "compact") return WalkLayout::kCompact;
  throw Error("layout must be bases or compact, not '" + text + "'", ErrorKind::kUsage);
}

void require_layout_supports(WalkLayout layout, GeodesicModel geodesics) {
  if (layout == WalkLayout::kCompact && geodesics != GeodesicModel::kFlat)
    throw Error(std::string("layout compact walks flat geodesics only, not geodesics ") +
                    geodesic_model_name(geodesics) + " (use layout bases, or geodesics flat)",
                ErrorKind::kUsage);
}

namespace {

template <typename Kernel>
class CpuWalker : public Walker {
 public:
  CpuWalker(const PackedMesh& mesh, unsigned threads, const char* precision_name,
            GeodesicModel model, int rays_in_flight, WalkLayout layout, bool simd)
      : mesh_(mesh, model, layout),
        model_(model),
        rays_in_flight_(rays_in_flight > 0 ? rays_in_flight : kDefaultCpuRaysInFlight),
        threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())),
        precision_name_(precision_name) {
    // The lane groups walk the double records, flat, on the bases layout.
    if (simd && std::is_same_v<Kernel, KernelDouble> && model == GeodesicModel::kFlat &&
        layout == WalkLayout::kBases)
      simd_ = simd_walk::target_walk();
  }

  void walk_into(const RayStart* rays, size_t count, int32_t max_steps, RayHit* hits,
                 const ProgressCallback& progress) override {
    WalkOptions options;
    options.max_steps = max_steps;
    options.geodesics = model_;
    // Rays are handed out in chunks from a shared counter so that threads which draw short rays
    // pick up more work.
    constexpr size_t kChunk = 256;
    std::atomic<size_t> next_chunk{0};
    std::atomic<size_t> done{0};
    // An exception in a pool thread would end the process (std::terminate): the first one is
    // kept, the other threads stop drawing chunks, and it is rethrown here after the join.
    std::mutex failure_mutex;
    std::exception_ptr failure;
    // Objects need the object step, which the lane groups do not take.
    const bool lanes = simd_.walk && !mesh_.objects;
    auto worker = [&](bool reports) {
      try {
        std::vector<typename Kernel::sm_ray_start> starts;
        std::vector<typename Kernel::sm_ray_hit> kernel_hits;
        for (;;) {
          const size_t first = next_chunk.fetch_add(kChunk);
          if (first >= count) break;
          const size_t last = std::min(count, first + kChunk);
          if (lanes) {
            starts.resize(last - first);
            kernel_hits.resize(last - first);
            for (size_t n = first; n < last; ++n)
              starts[n - first] = to_kernel_start<Kernel>(rays[n]);
            simd_.walk(mesh_.bases.data(), mesh_.face_boundary.data(), mesh_.base_count,
                       starts.data(), kernel_hits.data(), static_cast<int32_t>(last - first),
                       max_steps, simd_.lanes);
            for (size_t n = first; n < last; ++n) hits[n] = from_kernel_hit(kernel_hits[n - first]);
          } else {
            walk_rays_in_flight(mesh_, rays, first, last, options, rays_in_flight_, hits);
          }
          const size_t now = done.fetch_add(last - first) + (last - first);
          if (reports && progress) progress(now, count);
        }
      } catch (...) {
        next_chunk.store(count);
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    };
    const unsigned thread_count =
        static_cast<unsigned>(std::min<size_t>(threads_, std::max<size_t>(1, count / kChunk)));
    std::vector<std::thread> pool;
    for (unsigned n = 1; n < thread_count; ++n) pool.emplace_back(worker, false);
    worker(true);
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    if (progress) progress(count, count);
  }

  void set_objects(std::shared_ptr<const ObjectIndex> index) override {
    if (mesh_.layout == WalkLayout::kCompact && index && !index->empty())
      throw Error("objects: the compact layout walks no objects (layout compact); use layout bases",
                  ErrorKind::kUsage);
    // Refused before the walk starts, with a usage error naming the model.
    if (model_ == GeodesicModel::kConnection && index && !index->empty())
      throw Error("geodesics: connection does not walk scenes with objects yet", ErrorKind::kUsage);
    require_object_index(index.get(), static_cast<size_t>(mesh_.base_count) / kBasesPerTet);
    mesh_.objects = index ? kernel_objects<Kernel>(*index) : nullptr;
  }

  std::string description() const override {
    return std::string("CPU reference (") + precision_name_ + ", " + std::to_string(threads_) +
           " threads" +
           (simd_.walk && !mesh_.objects  // objects take the scalar object step
                ? std::string(", SIMD lanes: ") + simd_.name + " x" + std::to_string(simd_.lanes)
                : rays_in_flight_ > 1 ? ", " + std::to_string(rays_in_flight_) + " rays in flight"
                                      : std::string()) +
           model_suffix(model_) + (mesh_.layout == WalkLayout::kCompact ? ", compact layout" : "") +
           ")";
  }

 private:
  KernelMesh<Kernel> mesh_;  // with the smooth records when model_ is not flat
  GeodesicModel model_;
  int rays_in_flight_;
  unsigned threads_;
  const char* precision_name_;
  simd_walk::TargetWalk simd_;  // a null walk: the scalar walk
};

}  // namespace

namespace simd_walk {
#ifdef SPACEMESH_SIMD_WALK
WalkFunction target_function(const char* name) {
  const std::string target = name;
  if (target == "avx2" && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    return walk_avx2;
  if (target == "avx512" && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("fma"))
    return walk_avx512;
  return nullptr;
}
#else
WalkFunction target_function(const char*) {
  return nullptr;
}
#endif

TargetWalk target_walk() {
  TargetWalk t;
  if ((t.walk = target_function("avx512"))) {
    t.lanes = 8;
    t.name = "avx512";
  } else if ((t.walk = target_function("avx2"))) {
    t.lanes = 4;
    t.name = "avx2";
  }
  return t;
}
}  // namespace simd_walk

std::unique_ptr<Walker> make_cpu_walker(const PackedMesh& mesh, Precision precision,
                                        unsigned threads, GeodesicModel geodesics,
                                        int rays_in_flight, WalkLayout layout, CpuSimd simd) {
  require_layout_supports(layout, geodesics);
  if (rays_in_flight < 0)
    throw Error("rays_in_flight must be 0 (the default) or more, not " +
                std::to_string(rays_in_flight));
  if (rays_in_flight == 0) {
    if (const char* text = std::getenv("SPACEMESH_CPU_RAYS_IN_FLIGHT"); text && *text) {
      char* end = nullptr;
      const long value = std::strtol(text, &end, 10);
      if (*end != '\0' || value < 1 || value > 16)
        throw Error(
            std::string("SPACEMESH_CPU_RAYS_IN_FLIGHT must be a whole number 1..16, not '") + text +
            "'");
      rays_in_flight = static_cast<int>(value);
    }
  }
  bool lanes = simd == CpuSimd::kAuto;
  if (const char* text = std::getenv("SPACEMESH_CPU_SIMD"); text && *text) {
    const std::string value = text;
    if (value != "off" && value != "auto")
      throw Error("SPACEMESH_CPU_SIMD must be off or auto, not '" + value + "'");
    if (value == "off") lanes = false;
  }
  if (precision == Precision::kFloat)
    return std::make_unique<CpuWalker<KernelFloat>>(mesh, threads, "float", geodesics,
                                                    rays_in_flight, layout, lanes);
  return std::make_unique<CpuWalker<KernelDouble>>(mesh, threads, "double", geodesics,
                                                   rays_in_flight, layout, lanes);
}

// The direction d = du (b-a) + dv (c-a) + dw (e-a) of base `base`, in the chart and in R^4, both
// divided by its R^4 length: the mesh is affine per tet, so that length is the chart vector's
// metric length.
TangentDirection tangent_direction(const PackedMesh& mesh, int32_t base,
                                   const std::array<double, 3>& d) {
  const BaseVertices v = base_vertices(base % kBasesPerTet);
  const Tet& tet = mesh.tets[static_cast<size_t>(base / kBasesPerTet)];
  const int32_t towards[3] = {tet[v.b], tet[v.c], tet[v.e]};
  const int local_towards[3] = {v.b, v.c, v.e};
  const Vec3& chart_a = mesh.chart[tet[v.a]];
  // Without an embedding the corners are the tet's isometric placement: the length is right,
  // the R^4 direction means nothing outside the tet (callers report only the chart direction).
  const std::array<Vec4, 4> corners = tet_corner_positions(mesh, base / kBasesPerTet);
  const Vec4& embedding_a = corners[v.a];
  TangentDirection out;
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) out.chart[c] += d[k] * (mesh.chart[towards[k]][c] - chart_a[c]);
    for (int c = 0; c < 4; ++c)
      out.embedding[c] += d[k] * (corners[local_towards[k]][c] - embedding_a[c]);
  }
  const double length = norm(out.embedding);
  if (!(length > 0) || !std::isfinite(length)) return {};
  for (double& x : out.chart) x /= length;
  for (double& x : out.embedding) x /= length;
  return out;
}

TangentDirection exit_direction(const PackedMesh& mesh, const RayHit& hit) {
  if (hit.base < 0 || static_cast<size_t>(hit.base / kBasesPerTet) >= mesh.tets.size()) return {};
  return tangent_direction(mesh, hit.base, hit.direction);
}

TracedPath trace_path(const PackedMesh& mesh, const RayStart& ray, int32_t max_steps,
                      GeodesicModel geodesics, const ObjectIndex* objects) {
  KernelMesh<KernelDouble> kernel_mesh(mesh, geodesics);
  require_object_index(objects, mesh.tets.size());
  if (objects && !objects->empty()) kernel_mesh.objects = kernel_objects<KernelDouble>(*objects);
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
