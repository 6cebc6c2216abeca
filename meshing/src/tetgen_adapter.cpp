// The only file that includes tetgen.h. Converts between Plc/SpaceMesh and tetgenio.
#include <tetgen.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <sstream>
#include <unordered_map>

#include "face_key.h"
#include "spacemesh/meshing/tetrahedralize.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

std::string tetgen_switches(const TetgenOptions& options, bool refine, bool volume_list,
                            long extra_points = 0) {
  std::ostringstream s;
  s.precision(17);
  s << (refine ? "r" : "p") << "z";  // zero-based indices
  // The unsuitable hook is only consulted during quality refinement, so it needs -q.
  if (options.quality > 0)
    s << "q" << options.quality << "/" << options.min_dihedral;
  else if (options.unsuitable)
    s << "q" << 1e3;
  if (volume_list) s << "a";  // per-tet bounds from tetrahedronvolumelist
  if (options.max_volume > 0) s << "a" << options.max_volume;
  if (options.max_added_points > 0) s << "S" << options.max_added_points + extra_points;
  if (options.quiet) s << "Q";
  return s.str();
}

// TetGen's hook is a plain function pointer without user data, so the active criterion is
// reached through a thread-local slot for the duration of one tetrahedralize() call.
thread_local const TetUnsuitable* active_unsuitable = nullptr;

bool unsuitable_trampoline(REAL* pa, REAL* pb, REAL* pc, REAL* pd, REAL*, REAL) {
  const Vec3 a{pa[0], pa[1], pa[2]}, b{pb[0], pb[1], pb[2]}, c{pc[0], pc[1], pc[2]},
      d{pd[0], pd[1], pd[2]};
  return (*active_unsuitable)(a, b, c, d);
}

struct UnsuitableScope {
  UnsuitableScope(const TetgenOptions& options, tetgenio& in) {
    if (options.unsuitable) {
      active_unsuitable = &options.unsuitable;
      in.tetunsuitable = unsuitable_trampoline;
    }
  }
  ~UnsuitableScope() { active_unsuitable = nullptr; }
};

// Debian's libtet is built with assertions, and TetGen 1.5 can fail one deep in refinement
// (seen with hook-driven refinement near a horizon). An assertion calls abort(), which no
// exception can catch; while TetGen runs, SIGABRT therefore prints what happened and exits with
// status 1 (invalid input) instead of dumping core. Nothing has been written by then: outputs
// are only created after meshing. Only async-signal-safe calls are made in the handler.
extern "C" void tetgen_abort_handler(int) {
  static const char message[] =
      "spacemesh: error: TetGen stopped on an internal assertion while meshing (see its message "
      "above); try a different max_edge, tolerance, quality or min_dihedral\n";
  const ssize_t ignored = write(STDERR_FILENO, message, sizeof message - 1);
  (void)ignored;
  _exit(1);
}

struct AbortAsErrorScope {
  AbortAsErrorScope() { previous = std::signal(SIGABRT, tetgen_abort_handler); }
  ~AbortAsErrorScope() { std::signal(SIGABRT, previous); }
  void (*previous)(int) = SIG_DFL;
};

// Runs TetGen, turning its exit codes (thrown as int with TETLIBRARY) into Errors.
void run_tetgen(const std::string& switches, long max_added_points, tetgenio& in, tetgenio& out,
                TetgenStats* stats) {
  std::vector<char> buffer(switches.begin(), switches.end());
  buffer.push_back('\0');
  const auto start = std::chrono::steady_clock::now();
  try {
    const AbortAsErrorScope abort_scope;
    tetrahedralize(buffer.data(), &in, &out);
  } catch (int code) {
    std::string reason;
    switch (code) {
      case 1:
        reason = "out of memory";
        break;
      case 2:
        reason = "internal error";
        break;
      case 3:
        reason = "a self-intersection was detected in the input surfaces";
        break;
      case 4:
        reason = "a very small input feature size was detected";
        break;
      case 5:
        reason = "two very close input facets were detected";
        break;
      case 10:
        reason = "an input error was detected";
        break;
      default:
        reason = "exit code " + std::to_string(code);
        break;
    }
    throw Error("TetGen failed (switches '" + switches + "'): " + reason);
  }
  if (stats) {
    stats->seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // TetGen spends its -S budget to the last point only when it had more to insert.
    stats->point_budget_reached =
        max_added_points > 0 && out.numberofpoints - in.numberofpoints >= max_added_points;
  }
}

SpaceMesh mesh_from_tetgen(const tetgenio& out) {
  if (out.numberofcorners != 4) throw Error("TetGen returned non-linear tetrahedra");
  SpaceMesh mesh;
  mesh.chart.resize(out.numberofpoints);
  for (int i = 0; i < out.numberofpoints; ++i)
    for (int c = 0; c < 3; ++c) mesh.chart[i][c] = out.pointlist[3 * i + c];
  mesh.tets.resize(out.numberoftetrahedra);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int k = 0; k < 4; ++k) mesh.tets[t][k] = out.tetrahedronlist[4 * t + k];
  orient_tets_positively(mesh);
  compute_neighbors(mesh);
  // Boundary ids come from TetGen's face markers (boundary id + 1; 0 = unmarked).
  mesh.boundary_faces.clear();
  for (int f = 0; f < out.numberoftrifaces; ++f) {
    BoundaryFace face;
    for (int k = 0; k < 3; ++k) face.vertices[k] = out.trifacelist[3 * f + k];
    face.boundary_id = out.trifacemarkerlist ? out.trifacemarkerlist[f] - 1 : 0;
    mesh.boundary_faces.push_back(face);
  }
  rebuild_boundary_faces(mesh, -1);
  // Every face TetGen leaves unmatched must be one of its marked boundary faces; anything else
  // means its output has a gap (seen with TetGen 1.5.0 under aggressive refinement hooks).
  const auto unmarked = std::count_if(mesh.boundary_faces.begin(), mesh.boundary_faces.end(),
                                      [](const BoundaryFace& f) { return f.boundary_id < 0; });
  if (unmarked > 0)
    throw Error("TetGen returned an invalid mesh: " + std::to_string(unmarked) +
                " unmatched faces that are not on the boundary (first in tet " +
                std::to_string(std::find_if(mesh.boundary_faces.begin(), mesh.boundary_faces.end(),
                                            [](const BoundaryFace& f) { return f.boundary_id < 0; })
                                   ->tet) +
                "); try a slightly different tolerance, max_edge or quality");
  return mesh;
}

}  // namespace

SpaceMesh tetrahedralize_plc(const Plc& plc, const TetgenOptions& options, TetgenStats* stats) {
  if (plc.points.empty() || plc.facets.empty()) throw Error("cannot tetrahedralize an empty PLC");
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(plc.points.size());
  in.pointlist = new REAL[3 * plc.points.size()];
  for (size_t i = 0; i < plc.points.size(); ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + c] = plc.points[i][c];
  in.numberoffacets = static_cast<int>(plc.facets.size());
  in.facetlist = new tetgenio::facet[plc.facets.size()];
  in.facetmarkerlist = new int[plc.facets.size()];
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = plc.facets[f][k];
    in.facetmarkerlist[f] = plc.facet_boundary[f] + 1;
  }
  if (!plc.holes.empty()) {
    in.numberofholes = static_cast<int>(plc.holes.size());
    in.holelist = new REAL[3 * plc.holes.size()];
    for (size_t h = 0; h < plc.holes.size(); ++h)
      for (int c = 0; c < 3; ++c) in.holelist[3 * h + c] = plc.holes[h][c];
  }
  UnsuitableScope scope(options, in);
  run_tetgen(tetgen_switches(options, false, false), options.max_added_points, in, out, stats);
  return mesh_from_tetgen(out);
}

SpaceMesh refine_mesh(const SpaceMesh& mesh, const std::vector<double>& volume_bounds,
                      const TetgenOptions& options, TetgenStats* stats) {
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(mesh.chart.size());
  in.pointlist = new REAL[3 * mesh.chart.size()];
  for (size_t i = 0; i < mesh.chart.size(); ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + c] = mesh.chart[i][c];
  in.numberofcorners = 4;
  in.numberoftetrahedra = static_cast<int>(mesh.tets.size());
  in.tetrahedronlist = new int[4 * mesh.tets.size()];
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int k = 0; k < 4; ++k) in.tetrahedronlist[4 * t + k] = mesh.tets[t][k];
  const bool volume_list = !volume_bounds.empty();
  if (volume_list) {
    in.tetrahedronvolumelist = new REAL[mesh.tets.size()];
    for (size_t t = 0; t < mesh.tets.size(); ++t)
      in.tetrahedronvolumelist[t] = volume_bounds[t] > 0 ? volume_bounds[t] : -1.0;
  }
  in.numberoftrifaces = static_cast<int>(mesh.boundary_faces.size());
  in.trifacelist = new int[3 * mesh.boundary_faces.size()];
  in.trifacemarkerlist = new int[mesh.boundary_faces.size()];
  for (size_t f = 0; f < mesh.boundary_faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) in.trifacelist[3 * f + k] = mesh.boundary_faces[f].vertices[k];
    in.trifacemarkerlist[f] = mesh.boundary_faces[f].boundary_id + 1;
  }
  // TetGen -r counts the input's boundary points off its -S budget (all but the corners: a cube
  // mesh with 50 boundary points added 42 fewer than asked), so the budget is raised by their
  // number and "reached" still means the caller's budget of new points was spent.
  std::vector<char> on_boundary(mesh.chart.size(), 0);
  for (const BoundaryFace& f : mesh.boundary_faces)
    for (int32_t v : f.vertices) on_boundary[v] = 1;
  const long boundary_points = std::count(on_boundary.begin(), on_boundary.end(), 1);
  UnsuitableScope scope(options, in);
  run_tetgen(tetgen_switches(options, true, volume_list, boundary_points), options.max_added_points,
             in, out, stats);
  SpaceMesh refined = mesh_from_tetgen(out);
  refined.boundary_names = mesh.boundary_names;
  refined.metadata = mesh.metadata;
  return refined;
}

}  // namespace spacemesh
