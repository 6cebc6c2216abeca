// Walking many rays through packed bases, on the CPU reference (all cores, double or float) or
// on an OpenCL device (float, or double where cl_khr_fp64 exists). Both run the same walk code
// (tracer/kernels/walk.h). These are geodesics of a spatial slice (a Riemannian 3-space), not
// light in spacetime.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

// How a ray ended. The walk kernel's SM_STATUS_* codes (tracer/kernels/walk_common.h) have the
// same values; the host static_asserts that they agree.
enum class RayStatus : int32_t {
  kBoundary = 1,    // left the mesh through a boundary face
  kMaxSteps = 2,    // step cap reached (closed or looping spaces)
  kDegenerate = 3,  // zero/non-finite direction or a ray lost to rounding
  kOutside = 4,     // the start point is not in the mesh (set by the host, never by a walk)
  kObject = 5,      // met an object of the scene (RayHit::object; see scene.h)
  kLength = 6,      // walked RayStart::max_length (closed spaces have no boundary to reach)
};
inline constexpr std::array<RayStatus, 6> kRayStatuses = {
    RayStatus::kBoundary, RayStatus::kMaxSteps, RayStatus::kDegenerate,
    RayStatus::kOutside,  RayStatus::kObject,   RayStatus::kLength};
const char* ray_status_name(RayStatus status);

// A ray in a base: barycentric position and barycentric direction (see walk.h).
struct RayStart {
  int32_t base = 0;
  std::array<double, 3> position{};
  std::array<double, 3> direction{};
  // The walk ends at this geodesic length (status kLength), inside whatever tet it is in; 0 (or
  // less): no bound.
  double max_length = 0;
};

struct RayHit {
  RayStatus status = RayStatus::kDegenerate;
  int32_t base = -1;                 // where the walk stopped
  std::array<double, 3> position{};  // barycentric in `base`; on its base face at a boundary
  // The direction where the walk stopped (at a boundary: arriving at the exit face), as the
  // walk's barycentric direction in `base` (any length). exit_direction() turns it into a chart
  // vector and an R^4 tangent; the hit does not carry those, because every pixel of a frame holds
  // a hit and most callers never ask (a leaner hit keeps the frame's memory traffic down).
  std::array<double, 3> direction{};
  double length = 0;         // geodesic length, in R^4 units
  int32_t crossings = 0;     // interior faces crossed
  int32_t steps = 0;         // exit selections made
  int32_t boundary_id = -1;  // boundary id of the exit face, or -1
  // The object met (an index into the walker's ObjectIndex) when status is kObject, else -1;
  // position is then the hit point in `base`. It fills what was padding: RayHit stays 80 bytes.
  int32_t object = -1;
};

// How many hits ended in each status.
class RayStatusCounts {
 public:
  RayStatusCounts() = default;
  explicit RayStatusCounts(const std::vector<RayHit>& hits) {
    for (const RayHit& hit : hits) add(hit.status);
  }
  void add(RayStatus status) { ++counts_[index(status)]; }
  size_t operator[](RayStatus status) const { return counts_[index(status)]; }

 private:
  static size_t index(RayStatus status) { return static_cast<size_t>(status) - 1; }
  std::array<size_t, kRayStatuses.size()> counts_{};
};

// The chart vector (unit metric length) and the unit R^4 tangent of barycentric direction
// `direction` in base `base`; both zero when the direction has no length in R^4.
struct TangentDirection {
  Vec3 chart{};
  Vec4 embedding{};
};
TangentDirection tangent_direction(const PackedMesh& mesh, int32_t base,
                                   const std::array<double, 3>& direction);
// The exit direction of `hit` (walked on `mesh`): zero vectors when the hit has no usable base or
// its direction has no length (a degenerate ray, a ray that never started).
TangentDirection exit_direction(const PackedMesh& mesh, const RayHit& hit);

enum class Precision { kFloat, kDouble };

// How a walker holds the mesh. kBases: walk.h's twelve frame records per tet (960 B/tet in
// double, 480 in float). kCompact: walk_compact.h's one record per tet, the frames derived on the
// fly at each passage (176 B/tet in double, 96 in float); the hits agree with kBases' to rounding
// (tests/tracer/compact_walk_test.cpp). The compact layout walks flat geodesics only and no
// objects. Both the CPU and the OpenCL walker have both (OpenCL's compact entry walks one ray per
// work-item). docs/performance.md measures both.
enum class WalkLayout { kBases, kCompact };
const char* walk_layout_name(WalkLayout layout);  // "bases" | "compact"
// "bases" | "compact"; Error (usage) naming `layout` else.
WalkLayout parse_walk_layout(const std::string& text);
// Error (usage) naming `layout` and `geodesics` when `layout` cannot walk `geodesics`.
void require_layout_supports(WalkLayout layout, GeodesicModel geodesics);

using ProgressCallback = std::function<void(size_t done, size_t total)>;

class Walker {
 public:
  virtual ~Walker() = default;
  // Walks rays[0..count) up to max_steps exit selections each, writing hits[0..count). Callers
  // that walk in chunks (a frame) reuse one hit buffer this way instead of a vector per chunk.
  virtual void walk_into(const RayStart* rays, size_t count, int32_t max_steps, RayHit* hits,
                         const ProgressCallback& progress = {}) = 0;
  // The same, returning the hits.
  std::vector<RayHit> walk(const std::vector<RayStart>& rays, int32_t max_steps,
                           const ProgressCallback& progress = {}) {
    std::vector<RayHit> hits(rays.size());
    walk_into(rays.data(), rays.size(), max_steps, hits.data(), progress);
    return hits;
  }
  virtual std::string description() const = 0;  // e.g. "CPU reference (double, 2 threads)"
  // Objects for the following walks (index_objects of the same mesh), which then end a ray at
  // the first object surface it meets (RayStatus::kObject); null or empty: none, and the walk
  // runs exactly as without objects. The walker keeps the index alive.
  virtual void set_objects(std::shared_ptr<const ObjectIndex> index) = 0;
};

// The CPU reference; threads = 0 means all hardware threads. Each thread walks up to
// rays_in_flight rays in turn, one step each (0: $SPACEMESH_CPU_RAYS_IN_FLIGHT, 1..16, else
// kDefaultCpuRaysInFlight), meant to hide the latency of one ray's next load behind another's
// arithmetic; the hits do not depend on it. Two by default: on the 122k-tet wormhole, one thread,
// two rays in flight gained 1.13x and 1.17x for the flat walk over two bench runs (1.24x and
// 0.96x for the smooth model), four and eight less (docs/performance.md, the "rays in flight"
// ablation rows); on meshes that fit in cache the interleaving gains nothing. `layout`
// (WalkLayout above) must support `geodesics` (require_layout_supports, Error otherwise), and a
// compact walker refuses set_objects with objects.
//
// `simd`: with kAuto, a double flat walk on the bases layout without objects runs in SIMD lane
// groups (tracer/kernels/walk_lanes.h) where the CPU has AVX2 and FMA (4 rays per group) or
// AVX-512 (8), from objects built for those targets and chosen at run time; the hits are the
// scalar walk's bit for bit, and rays_in_flight does not apply then. $SPACEMESH_CPU_SIMD=off, or
// kOff, keeps the scalar walk. docs/performance.md measures it (ablation row "SIMD lanes").
inline constexpr int kDefaultCpuRaysInFlight = 2;
enum class CpuSimd { kAuto, kOff };
std::unique_ptr<Walker> make_cpu_walker(
    const PackedMesh& mesh, Precision precision = Precision::kDouble, unsigned threads = 0,
    GeodesicModel geodesics = GeodesicModel::kFlat, int rays_in_flight = 0,
    WalkLayout layout = WalkLayout::kBases, CpuSimd simd = CpuSimd::kAuto);

struct OpenClDeviceInfo {
  int platform = 0;
  int device = 0;
  std::string platform_name;
  std::string device_name;
  bool has_fp64 = false;
};
// Every OpenCL device of every platform; empty when there is no OpenCL platform at all, and in a
// build without OpenCL (SPACEMESH_OPENCL=OFF, see backends.h), where make_opencl_walker throws.
std::vector<OpenClDeviceInfo> list_opencl_devices();

// Builds the walk kernel for platform/device (indices as in list_opencl_devices). Throws Error
// with the OpenCL build log if compilation fails, or if double is asked of a device without
// cl_khr_fp64.
// work_group_size: rays per work-group, 0 for the driver's choice; without it,
// $SPACEMESH_OPENCL_LOCAL_SIZE, else kDefaultWorkGroupSize (docs/performance.md measures the
// choice).
inline constexpr size_t kDefaultWorkGroupSize = 0;
// rays_in_flight: rays each work-item walks in turn, one step each (the kernel's
// sm_walk_rays_lanes, kOpenClRaysPerLane rays per lane and work-item), as the CPU reference's
// rays_in_flight; the hits do not depend on it. 0: $SPACEMESH_OPENCL_RAYS_IN_FLIGHT
// (1..kMaxOpenClRaysInFlight), else on a CPU device kDefaultOpenClCpuRaysInFlight for the flat
// walk and kDefaultOpenClCpuSmoothRaysInFlight for a smooth model, and 1 (one ray per work-item)
// on a GPU. On PoCL here the flat walk lost with 2-8 in flight (0.64-0.92x) and the smooth
// model gained with 4 (1.37x, 1.20x) in two bench runs (docs/performance.md). Scenes with objects
// always walk one ray per work-item. kMaxOpenClRaysInFlight is walk.cl's SM_MAX_LANES.
// layout (WalkLayout above): kCompact walks walk.cl's sm_walk_rays_compact on one record per
// tet, flat geodesics only (Error, usage, else), one ray per work-item whatever rays_in_flight.
inline constexpr int kMaxOpenClRaysInFlight = 8;
inline constexpr int kOpenClRaysPerLane = 4;
inline constexpr int kDefaultOpenClCpuRaysInFlight = 1;
inline constexpr int kDefaultOpenClCpuSmoothRaysInFlight = 4;
std::unique_ptr<Walker> make_opencl_walker(const PackedMesh& mesh, int platform, int device,
                                           Precision precision = Precision::kFloat,
                                           std::optional<size_t> work_group_size = std::nullopt,
                                           GeodesicModel geodesics = GeodesicModel::kFlat,
                                           int rays_in_flight = 0,
                                           WalkLayout layout = WalkLayout::kBases);

// One ray on the CPU reference in double, recording every face crossing: points[0] is the start,
// the last the end.
struct PathPoint {
  int32_t base = -1;
  std::array<double, 3> position{};  // barycentric in `base`
  double length = 0;                 // geodesic length from the start
};
struct TracedPath {
  RayHit hit;
  std::vector<PathPoint> points;
};
// With `objects` (index_objects of the same mesh) the path ends on the first object it meets.
TracedPath trace_path(const PackedMesh& mesh, const RayStart& ray, int32_t max_steps,
                      GeodesicModel geodesics = GeodesicModel::kFlat,
                      const ObjectIndex* objects = nullptr);

}  // namespace spacemesh
