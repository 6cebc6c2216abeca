// The fidelity study: how far the mesh tracer's geodesics land from the exact ones, as the mesh
// is refined, for the spherically symmetric spaces that the space registry gives an exact
// reference (FidelityDefaults in meshing/spaces.h: black hole, hypercone). These are geodesics of a
// spatial slice (a Riemannian 3-space), not light in spacetime.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace spacemesh::bench {

// The spaces whose registry entry names an exact radial reference (meshing/spaces.h).
std::vector<std::string> default_fidelity_spaces();

struct FidelityOptions {
  std::vector<std::string> spaces = default_fidelity_spaces();
  // Refinement series per space; a space missing here gets default_series(). "uniform" values
  // are Resolution::max_edge (R^4 edge bound), "tolerance" values Resolution::tolerance.
  std::map<std::string, std::vector<double>> uniform;
  std::map<std::string, std::vector<double>> tolerance;
  int rays = 1000;  // per space, the same set at every resolution
  uint64_t seed = 20240605;
  double near_fraction = 0.3;  // share of rays aimed to graze the inner sphere (the horizon)
  bool opencl = true;          // also walk on the first OpenCL device, in float
  bool cpu_float = true;       // also the CPU reference in float (what OpenCL computes)
  unsigned threads = 0;        // CPU walker threads; 0 = all
  int32_t max_steps = 200000;  // step cap per ray; capped rays count as ErrorStats::max_steps
  bool models = true;          // also the smooth-launch and smooth-geodesic engines
  bool variants = true;        // with models: also the measured variants (smooth-unlifted,
                               // smooth-estimated-normals)
  // The picture row: a pinhole view from a fixed eye per space, every pixel against its exact
  // geodesic; 0 x 0 skips it.
  int picture_width = 160, picture_height = 120;
  std::function<void(const std::string&)> progress;  // one line per mesh
};

// The documented default series (4+ resolutions each, coarse to fine), from the space registry.
std::vector<double> default_uniform_series(const std::string& space);
std::vector<double> default_tolerance_series(const std::string& space);
// Cheap series for the ctest: 4 coarse resolutions.
std::vector<double> quick_uniform_series(const std::string& space);

// Error statistics of one engine on one mesh. Angles are in radians.
struct ErrorStats {
  size_t rays = 0;        // rays compared (started in the mesh, left it through the same
                          // boundary as the exact geodesic)
  size_t mismatched = 0;  // left through the other boundary than the exact geodesic
  size_t failed = 0;      // did not start (outside the mesh), or the walk ended degenerate
  size_t max_steps = 0;   // the walk reached its step cap before any boundary
  // Exit position: the angle, seen from the centre, between the mesh exit point and the exact
  // one on the boundary sphere.
  double position_median = 0, position_p95 = 0;
  // Exit direction: the angle between the mesh ray's last R^4 direction (RayHit's) and the exact
  // unit tangent; -1 when no ray was compared.
  double direction_median = -1, direction_p95 = -1;
  double length_median = 0, length_p95 = 0;  // |L_mesh - L_exact| / L_exact
  double near_position_median = 0;           // position error over the near-horizon rays only
  double near_position_p95 = 0;
  size_t near_rays = 0, near_mismatched = 0;
  double trace_seconds = 0;
  // Observed order of position_median against the previous row (0 on a series' first row).
  double order_position = 0;
  // The picture row (engines that ran it): of the pixels whose exact geodesic leaves the space,
  // the share whose exit point is within 0.1 and 0.5 degrees of the exact one (a pixel leaving
  // through the other boundary counts as outside both), and how many left through the other one.
  size_t picture_pixels = 0, picture_mismatched = 0;
  double picture_within_0_1_deg = -1, picture_within_0_5_deg = -1;
  // The same with the mesh exit point moved along the exit direction onto the true boundary
  // sphere, which removes the polyhedral boundary's own error (the mesh's faces lie inside the
  // spheres) and leaves the walk's.
  double picture_sphere_within_0_1_deg = -1, picture_sphere_within_0_5_deg = -1;
  double sphere_position_median = -1;  // position_median, likewise moved onto the sphere
};

// The engines of the model comparison, all CPU double on the same rays: geodesic model, launch,
// and where the vertex normals come from. "cpu-double" is flat geodesics with the affine launch.
struct FidelityEngine {
  std::string name;
  std::string geodesics;           // "flat" | "smooth" | "smooth-unlifted" | "smooth-quadratic"
  std::string launch;              // "affine" | "smooth"
  bool estimated_normals = false;  // normals from the mesh (estimate_vertex_normals), not exact
};
const std::vector<FidelityEngine>& fidelity_model_engines();

struct FidelityRow {
  std::string space;
  std::string series;    // "uniform" | "tolerance"
  double parameter = 0;  // max_edge or tolerance
  size_t tets = 0, vertices = 0;
  double mesh_seconds = 0;
  double achieved_deviation = 0;  // GenerateResult::max_deviation
  // "cpu-double", "cpu-double-matched-start", "cpu-float", "opencl-float"
  std::map<std::string, ErrorStats> engines;
  // Observed order against the previous row of the same series, with h ~ tets^(-1/3):
  // p = log(e_prev / e) / log(h_prev / h), for the cpu-double medians. 0 on a series' first row.
  double order_position = 0, order_direction = 0, order_length = 0;
  // The same for engine "cpu-double-matched-start": exact geodesics launched along the mesh
  // ray's own first R^4 direction (projected on the smooth tangent space), which leaves only
  // the error made along the way.
  double order_position_matched = 0;
};

struct FidelityTable {
  std::vector<FidelityRow> rows;
  int rays = 0;
  uint64_t seed = 0;
  std::string opencl_device;  // empty when no OpenCL platform was found or it was off
  std::string machine;        // CPU model and thread count
};

FidelityTable run_fidelity_study(const FidelityOptions& options);

std::string fidelity_markdown(const FidelityTable& table);  // the docs/fidelity.md body
std::string fidelity_json(const FidelityTable& table);      // the docs/fidelity.json text

}  // namespace spacemesh::bench
