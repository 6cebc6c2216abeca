// Navigation inside a space-mesh: a camera held as a base, a barycentric position and a frame in
// that base, moved along geodesics tet by tet exactly as rays walk (same exit selection, passage
// and, in the smooth model, the same per-tet turn), with the frame carried across every face
// (dissertation §4.7, docs/tracer.md "Navigation"). What the viewer, `spacetrace fly` and
// `spacetrace animate` move their cameras with.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

// A camera inside the mesh. look and up are barycentric directions of `base`, unit and
// orthogonal in the R^4 metric of its tet; right is derived (navigation_right).
struct NavigationState {
  int32_t base = -1;                 // 12 * tet + slot
  std::array<double, 3> position{};  // barycentric (u, v, w) in base
  std::array<double, 3> look{};
  std::array<double, 3> up{};
  int32_t tet() const { return base / kBasesPerTet; }
};

// The camera in chart terms: a chart point and chart vectors of unit metric length (the R^4
// metric of the tet's affine map for the affine launch, the smooth metric J^T J for the smooth
// launch), which is what CameraSpec takes.
struct ChartView {
  Vec3 eye{};
  Vec3 look{};
  Vec3 up{};
};

// The state of a chart camera: the eye located as the Camera locates it (slot kStartSlot of the
// containing tet), look and up mapped to barycentric directions as the Camera maps them under
// `launch` and made orthonormal in the tet's R^4 metric (look first). Throws Error if the eye is
// outside the mesh (names `eye`), or look/up are zero, non-finite or parallel (ErrorKind::kUsage,
// naming `look` and `up`).
NavigationState navigation_state(const PackedMesh& mesh, const PointLocator& locator,
                                 const ChartView& view, LaunchModel launch = LaunchModel::kAffine);

// The chart camera of a state: the inverse of navigation_state's maps at the state's point (for
// the smooth launch, where the tet has Jacobians; else the affine map). Rendering a CameraSpec
// made from it (camera_spec) with the same launch gives the view from the state.
ChartView chart_view(const PackedMesh& mesh, const NavigationState& state,
                     LaunchModel launch = LaunchModel::kAffine);
// `base` with eye, look, up and launch replaced (fov and size kept).
CameraSpec camera_spec(const ChartView& view, LaunchModel launch, CameraSpec base = {});

// The barycentric right vector: unit, orthogonal to look and up in the metric, oriented as the
// Camera's right (chart look x up), so that strafing right moves towards the image's right.
std::array<double, 3> navigation_right(const PackedMesh& mesh, const NavigationState& state);

// The walk data moves read (kernel bases, face boundaries and, for a smooth model, the per-tet
// smooth records), built once per mesh and model: building them is O(mesh), a move is O(tets
// crossed). Keeps a reference to `mesh`, which must outlive it.
class NavigationMesh {
 public:
  NavigationMesh(const PackedMesh& mesh, GeodesicModel geodesics);
  ~NavigationMesh();
  NavigationMesh(NavigationMesh&&) noexcept;
  const PackedMesh& mesh() const { return mesh_; }
  GeodesicModel geodesics() const { return geodesics_; }
  struct Data;
  const Data& data() const { return *data_; }

 private:
  const PackedMesh& mesh_;
  GeodesicModel geodesics_;
  std::unique_ptr<Data> data_;
};

// The frame direction a move follows: look, right (strafe) or up (vertical).
enum class MoveDirection { kForward, kStrafe, kVertical };

enum class MoveStatus {
  kOk,          // the whole distance was covered
  kBoundary,    // stopped on a boundary face (no tunnelling out of the space)
  kMaxSteps,    // the step cap was reached first
  kDegenerate,  // the direction was lost to rounding (a geodesic grazing a face)
};
const char* move_status_name(MoveStatus status);  // "ok" | "boundary" | "max_steps" | ...

struct MoveOptions {
  // R^4 length to cover; negative moves against the direction (backward, left, down).
  double distance = 0;
  MoveDirection direction = MoveDirection::kForward;
  // Exit selections (tets visited) at most; a looping space otherwise could take any number.
  int32_t max_steps = 1000000;
};

struct MoveResult {
  NavigationState state;
  MoveStatus status = MoveStatus::kOk;
  double distance = 0;       // R^4 length covered (>= 0)
  int32_t crossings = 0;     // interior faces crossed
  int32_t boundary_id = -1;  // where status is kBoundary
};

// Moves along the geodesic that starts in the chosen frame direction, walking it as a ray of the
// mesh's geodesic model (the kernel's own step, so faces are crossed exactly as rays cross them)
// and stopping after exactly |distance|. look and up go through the same maps as the walked
// direction at every step (slot rotations, the passage and, in the smooth model, the same turn
// from entry to exit normal and the same hinge projection), and are made orthonormal again in
// each new tet's metric (look first). At a boundary the state stays on the boundary face, in the
// exit base. Throws Error for a state whose base is not in the mesh or whose frame is zero.
MoveResult move(const NavigationMesh& mesh, const NavigationState& state,
                const MoveOptions& options);

// Rotates the frame in place, intrinsically, in the order yaw, pitch, roll (degrees): positive
// yaw turns look towards right (about up), positive pitch turns look towards up (about right),
// positive roll turns up towards right (about look).
struct TurnOptions {
  double yaw_degrees = 0;
  double pitch_degrees = 0;
  double roll_degrees = 0;
};
NavigationState turn(const PackedMesh& mesh, const NavigationState& state,
                     const TurnOptions& options);

// The metric inner product of two barycentric directions of `base` (R^4 dot product of their
// images), and the largest deviation of the state's frame from orthonormality in it.
double metric_dot(const PackedMesh& mesh, int32_t base, const std::array<double, 3>& x,
                  const std::array<double, 3>& y);
double frame_orthonormality_error(const PackedMesh& mesh, const NavigationState& state);

}  // namespace spacemesh
