// The generate pipeline: spec -> chart domain (PLC) -> TetGen -> lift to R^4 -> refinement driven
// by R^4 edge length and embedding deviation -> checks.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "builtin_spaces.h"
#include "cgal_adapter.h"
#include "space_registry.h"
#include "spacemesh/meshing/periodic.h"
#include "spacemesh/meshing/quality.h"
#include "spacemesh/meshing/smooth_data.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/meshing/tetrahedralize.h"
#include "spacemesh/util/content_hash.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"
#include "spacemesh/util/numbers.h"
#include "spacemesh/util/parallel.h"
#include "spacemesh/util/timing.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

namespace {

using Clock = SteadyClock;

void append_surface(Plc& plc, const TriangleSurface& s, int32_t boundary_id) {
  const auto offset = static_cast<int32_t>(plc.points.size());
  plc.points.insert(plc.points.end(), s.vertices.begin(), s.vertices.end());
  for (const Tri& f : s.faces) {
    plc.facets.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    plc.facet_boundary.push_back(boundary_id);
  }
}

// Icosphere level whose edge (about 1.05 R / 2^level) is at most the target edge.
int sphere_level(double radius, double target_edge) {
  if (!(target_edge > 0)) return 3;
  const int level = static_cast<int>(std::ceil(std::log2(1.0515 * radius / target_edge)));
  return std::clamp(level, 2, 6);
}

double regular_edge_for_volume(double volume) {
  return std::cbrt(6.0 * std::sqrt(2.0) * volume);
}

Plc build_plc(const BuiltinSpace& space, const SurfaceLoader& load_surface) {
  Plc plc;
  const Domain& d = space.domain;
  const Resolution& r = space.resolution;
  switch (d.kind) {
    case Domain::Kind::kBox:
      append_surface(plc, make_box_surface(d.box_min, d.box_max, 1), 0);
      break;
    case Domain::Kind::kBall:
    case Domain::Kind::kShell:
      for (const SpherePlan& s : space.spheres) {
        int level = r.sphere_subdivisions;
        if (level < 0) {
          if (r.max_edge > 0)
            level = sphere_level(s.areal_radius, r.max_edge);
          else if (r.max_volume > 0)
            level = sphere_level(s.chart_radius, regular_edge_for_volume(r.max_volume));
          else
            level = 3;
        }
        append_surface(plc, make_icosphere(s.chart_radius, level), s.boundary_id);
      }
      if (d.kind == Domain::Kind::kShell) plc.holes.push_back({0, 0, 0});
      break;
    case Domain::Kind::kSurfaces: {
      if (!load_surface) throw Error("space 'surfaces' needs a surface reader (io library)");
      std::vector<TriangleSurface> surfaces;
      for (const std::string& file : d.surface_files) {
        TriangleSurface s = load_surface(file);
        const SurfaceReport report = check_surface(s);
        if (!report.ok()) throw Error(file + ": " + report.describe());
        surfaces.push_back(std::move(s));
      }
      for (size_t i = 1; i < surfaces.size(); ++i) {
        if (!surface_inside(surfaces[i], surfaces[0]))
          throw Error(d.surface_files[i] +
                      ": the inner surface is not strictly inside the outer "
                      "surface " +
                      d.surface_files[0] + " (it pokes out or touches it)");
        for (size_t j = 1; j < i; ++j) {
          // Crossing holes would give TetGen intersecting facets, which it cannot mesh (it
          // crashed on them), so they are refused here with both names.
          if (surfaces_intersect(surfaces[i], surfaces[j]))
            throw Error(d.surface_files[i] + " and " + d.surface_files[j] +
                        ": inner surfaces must not cross, touch or coincide");
          if (surface_inside(surfaces[i], surfaces[j]) || surface_inside(surfaces[j], surfaces[i]))
            throw Error(d.surface_files[i] + " and " + d.surface_files[j] +
                        ": inner surfaces must not be nested");
        }
        plc.holes.push_back(interior_point(surfaces[i]));
      }
      for (size_t i = 0; i < surfaces.size(); ++i)
        append_surface(plc, surfaces[i], static_cast<int32_t>(i));
      break;
    }
  }
  return plc;
}

// The inscribed polyhedral spheres leave thin caps between their facets and the true spheres.
// A point in the cap of a hole sphere (|p| < R) is moved radially onto it; this is what happens to
// TetGen's Steiner points on that sphere's facets, and the refinement hook sees the same map.
Vec3 clamp_to_hole_spheres(const Vec3& p, const std::vector<SpherePlan>& spheres) {
  const double n = norm(p);
  for (const SpherePlan& s : spheres)
    if (s.hole && n < s.chart_radius && n > 0)
      return {p[0] * s.chart_radius / n, p[1] * s.chart_radius / n, p[2] * s.chart_radius / n};
  return p;
}

// Steiner points that TetGen put on a sphere's flat facets are moved onto the true sphere.
void project_sphere_boundaries(SpaceMesh& mesh, const std::vector<SpherePlan>& spheres) {
  if (spheres.empty()) return;
  const std::vector<Vec3> before = mesh.chart;
  std::vector<char> on_boundary(mesh.chart.size(), 0);
  for (const BoundaryFace& f : mesh.boundary_faces)
    for (int32_t v : f.vertices) on_boundary[v] = 1;
  for (Vec3& p : mesh.chart) p = clamp_to_hole_spheres(p, spheres);
  for (const BoundaryFace& f : mesh.boundary_faces) {
    for (const SpherePlan& s : spheres) {
      if (s.boundary_id != f.boundary_id) continue;
      for (int32_t v : f.vertices) {
        Vec3& p = mesh.chart[v];
        const double n = norm(p);
        for (double& c : p) c *= s.chart_radius / n;
      }
    }
  }
  // A vertex moved by less than a sagitta can still invert a thin tet. Such moves are undone,
  // interior vertices first; a boundary vertex keeps its facet position only where its own move
  // would invert a tet (judged by CGAL's exact predicate, as the checks do).
  for (int round = 0; round < 2; ++round) {
    for (bool reverted = true; reverted;) {
      reverted = false;
      const std::vector<int8_t> signs = cgal::exact_tet_orientations(mesh.chart, mesh.tets);
      for (size_t t = 0; t < mesh.tets.size(); ++t) {
        if (signs[t] == 1) continue;
        for (int32_t v : mesh.tets[t])
          if ((round == 1 || !on_boundary[v]) && mesh.chart[v] != before[v]) {
            mesh.chart[v] = before[v];
            reverted = true;
          }
      }
    }
  }
}

// Barycentric sample points of the order-4 lattice, vertices excluded (31 points).
const std::vector<std::array<double, 4>>& deviation_samples() {
  static const std::vector<std::array<double, 4>> samples = [] {
    std::vector<std::array<double, 4>> s;
    const int n = 4;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        for (int k = 0; i + j + k <= n; ++k) {
          const int l = n - i - j - k;
          if (std::max({i, j, k, l}) == n) continue;
          s.push_back({double(i) / n, double(j) / n, double(k) / n, double(l) / n});
        }
    return s;
  }();
  return samples;
}

// How far the linear tet is from the embedded space at chart point x, whose linear image is
// `linear`: the offset X(x) - L(x) measured along the space's unit normal n(x), which is the
// distance from L(x) to the hypersurface to first order. The offset itself can be unbounded
// where the chart is singular (the black hole's w = 2 sqrt(rs (r - rs)) at the horizon, where
// the hypersurface is smooth but vertical in w), while its normal part is not. Where the
// Jacobian gives no normal (not finite, or rank < 3) the whole offset is taken.
double normal_distance(const Vec3& x, const Vec4& linear, const Embedding& embedding) {
  const Vec4 offset = sub(embedding.map(x), linear);
  const std::array<Vec4, 3> j = embedding_jacobian(embedding, x);
  const Vec4 n = hyperplane_normal(j[0], j[1], j[2]);
  return norm(n) > 0 ? std::abs(dot(offset, n)) : norm(offset);
}

// Largest normal distance (normal_distance) of the tet's linear interpolation from the embedded
// space over the lattice samples of one tet; stops early once `stop_above` is exceeded.
double sampled_deviation(const std::array<Vec3, 4>& corners, const Vec4 (&e)[4],
                         const Embedding& embedding, double stop_above = INFINITY) {
  double worst = 0;
  for (const auto& lambda : deviation_samples()) {
    Vec3 x{0, 0, 0};
    Vec4 linear{0, 0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) x[c] += lambda[k] * corners[k][c];
      for (int c = 0; c < 4; ++c) linear[c] += lambda[k] * e[k][c];
    }
    worst = std::max(worst, normal_distance(x, linear, embedding));
    if (worst > stop_above) break;
  }
  return worst;
}

// The refinement criterion, shared by TetGen's hook and the checks after it: a tet is split if
// an R^4 edge is longer than max_edge or the tet's linear interpolation lies farther than the
// tolerance from the embedded space (along its normal) at any lattice sample.
bool tet_needs_refinement(const std::array<Vec3, 4>& corners, const Embedding& embedding,
                          const Resolution& res) {
  Vec4 e[4];
  for (int k = 0; k < 4; ++k) e[k] = embedding.map(corners[k]);
  // Where the embedding is singular (1/x at x = 0) no split can meet a bound: refinement would
  // chase the singularity until the memory bound stops it. Such tets are left alone, and the
  // lift names the vertex where the embedding is not finite.
  for (const Vec4& p : e)
    for (double c : p)
      if (!std::isfinite(c)) return false;
  if (res.max_edge > 0) {
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        double sq = 0;
        for (int c = 0; c < 4; ++c) sq += (e[a][c] - e[b][c]) * (e[a][c] - e[b][c]);
        if (sq > res.max_edge * res.max_edge) return true;
      }
  }
  if (res.tolerance > 0 && !embedding.linear) {
    const double deviation = sampled_deviation(corners, e, embedding, res.tolerance);
    return std::isfinite(deviation) && deviation > res.tolerance;
  }
  return false;
}

// Tets whose metric lengths are this close to unrealisable (relative_cayley_menger) are split.
constexpr double kMinMetricTetShape = 1e-5;

// A metric space's refinement criterion: a tet is split when one of its edges is longer than
// max_edge in the metric (each edge by Gauss-Legendre quadrature along its chart segment), when
// the metric varies over it by more than the tolerance (metric_relative_variation), or when its
// lengths are nearly those of no tet. Where
// the metric cannot be evaluated or is not positive definite the tet is left alone: refinement
// could not cure it, and assign_metric_edge_lengths names the point afterwards.
bool metric_tet_needs_refinement(const std::array<Vec3, 4>& corners, const Metric& metric,
                                 const Resolution& res) {
  TetEdgeLengths lengths{};
  try {
    for (int e = 0; e < 6; ++e)
      lengths[e] = metric_segment_length(metric, corners[kTetEdgeVertices[e][0]],
                                         corners[kTetEdgeVertices[e][1]]);
  } catch (const Error&) {
    return false;
  }
  if (res.max_edge > 0)
    for (double l : lengths)
      if (l > res.max_edge) return true;
  // A tet is flat, so it carries one constant metric: the tolerance bounds how far the true metric
  // strays from it over the tet, which is what a piecewise-flat mesh gets wrong where the metric
  // changes fast (the throat of a wormhole, the stretched shell near a horizon).
  if (res.tolerance > 0) {
    try {
      if (metric_relative_variation(metric, corners) > res.tolerance) return true;
    } catch (const Error&) {
      return false;
    }
  }
  // A chart tet that is thin in the metric (the metric stretches it across its short height) can
  // get six lengths that no flat tet has, which edge_lengths_realisable refuses. Splitting it
  // cures that: on smaller tets the metric is nearly constant, under which a chart tet of
  // TetGen's quality keeps a shape well above this bound.
  return relative_cayley_menger(lengths) < kMinMetricTetShape;
}

bool needs_refinement(const std::array<Vec3, 4>& corners, const BuiltinSpace& space,
                      const Resolution& res) {
  return space.metric ? metric_tet_needs_refinement(corners, space.metric, res)
                      : tet_needs_refinement(corners, space.embedding, res);
}

std::string fmt(double v) {
  return format_number(v, 4);
}

// --- Memory estimates, made before TetGen or an extrusion allocates anything large. -----------
// The constants were measured on this pipeline (docs/errors.md, "Resource limits"); they only
// need to be right within a small factor, since they guard against absurd requests.

// Peak resident bytes per tet of a generate run: TetGen's pools, the SpaceMesh arrays, the checks'
// face and link maps, VTK's copy for the writer and the 12 packed bases of a .bases output.
constexpr double kBytesPerTet = 3200;
// TetGen with -a V (radius-edge 1.5, 10 degrees) makes about this many tets per V of volume.
constexpr double kTetsPerVolumeBound = 2.0;
// With every R^4 edge at most h, about this many tets per volume of a regular tet of edge h.
constexpr double kTetsPerEdgeBound = 5.0;

double regular_tet_volume(double edge) {
  return edge * edge * edge / (6.0 * std::sqrt(2.0));
}

// Volume enclosed by the facets of one boundary id (a closed surface), by the divergence theorem.
double enclosed_volume(const Plc& plc, int32_t boundary_id) {
  double six_volume = 0;
  const Vec3* origin = nullptr;
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    if (plc.facet_boundary[f] != boundary_id) continue;
    const Vec3& a = plc.points[plc.facets[f][0]];
    const Vec3& b = plc.points[plc.facets[f][1]];
    const Vec3& c = plc.points[plc.facets[f][2]];
    if (!origin) origin = &a;  // a point on the surface keeps the sum well conditioned
    const Vec3& o = *origin;
    const double u[3] = {a[0] - o[0], a[1] - o[1], a[2] - o[2]};
    const double v[3] = {b[0] - o[0], b[1] - o[1], b[2] - o[2]};
    const double w[3] = {c[0] - o[0], c[1] - o[1], c[2] - o[2]};
    six_volume += u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                  u[2] * (v[0] * w[1] - v[1] * w[0]);
  }
  return std::abs(six_volume) / 6.0;
}

// The chart domain's volume: the outer surface (boundary id 0) minus the holes.
double plc_volume(const Plc& plc) {
  int32_t max_id = 0;
  for (int32_t id : plc.facet_boundary) max_id = std::max(max_id, id);
  double volume = enclosed_volume(plc, 0);
  for (int32_t id = 1; id <= max_id; ++id) volume -= enclosed_volume(plc, id);
  return std::max(volume, 0.0);
}

// The domain's volume measured in R^4: a coarse Delaunay mesh of the PLC (no quality bound, so
// it has about as many tets as the boundary has points), each tet lifted linearly. Points where
// the embedding fails are skipped; lift_vertices reports them later with their vertex id.
double embedded_volume(const Plc& plc, const Embedding& embedding) {
  TetgenOptions coarse;
  coarse.quality = 0;
  const SpaceMesh mesh = tetrahedralize_plc(plc, coarse, nullptr);
  std::vector<Vec4> lifted(mesh.chart.size());
  std::vector<char> ok(mesh.chart.size(), 1);
  for (size_t v = 0; v < mesh.chart.size(); ++v) {
    try {
      lifted[v] = embedding.map(mesh.chart[v]);
    } catch (const Error&) {
      ok[v] = 0;
    }
    for (double c : lifted[v]) ok[v] = ok[v] && std::isfinite(c);
  }
  double volume = 0;
  for (const Tet& t : mesh.tets) {
    if (!ok[t[0]] || !ok[t[1]] || !ok[t[2]] || !ok[t[3]]) continue;
    double e[3][4], g[3][3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 4; ++c) e[k][c] = lifted[t[k + 1]][c] - lifted[t[0]][c];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        g[i][j] = 0;
        for (int c = 0; c < 4; ++c) g[i][j] += e[i][c] * e[j][c];
      }
    const double det = g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) -
                       g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0]) +
                       g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
    volume += std::sqrt(std::max(det, 0.0)) / 6.0;
  }
  return volume;
}

// The domain's volume in a metric: a coarse Delaunay mesh of the PLC, each tet's chart volume
// times sqrt(det g) at its centroid. Tets where the metric fails are skipped (reported later).
double metric_volume(const Plc& plc, const Metric& metric) {
  TetgenOptions coarse;
  coarse.quality = 0;
  const SpaceMesh mesh = tetrahedralize_plc(plc, coarse, nullptr);
  double volume = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& v = mesh.tets[t];
    Vec3 centroid{0, 0, 0};
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) centroid[c] += 0.25 * mesh.chart[v[k]][c];
    try {
      const MetricComponents g = metric.tensor(centroid);
      const double det = g[0] * (g[3] * g[5] - g[4] * g[4]) - g[1] * (g[1] * g[5] - g[4] * g[2]) +
                         g[2] * (g[1] * g[4] - g[3] * g[2]);
      if (std::isfinite(det) && det > 0)
        volume += std::abs(chart_volume(mesh, static_cast<int32_t>(t))) * std::sqrt(det);
    } catch (const Error&) {
    }
  }
  return volume;
}

// The mean edge length of the PLC's facets.
double mean_facet_edge(const Plc& plc) {
  double sum = 0;
  for (const Tri& f : plc.facets)
    for (int k = 0; k < 3; ++k) sum += norm(sub(plc.points[f[k]], plc.points[f[(k + 1) % 3]]));
  return plc.facets.empty() ? 0 : sum / (3.0 * static_cast<double>(plc.facets.size()));
}

// Refuses a TetGen space whose tet count, estimated from its volume and edge bounds, would not
// fit in `limit` bytes. The cheap estimates come first, so an absurd request is refused before
// even the coarse mesh for the R^4 volume is built.
void require_tetgen_memory(const Plc& plc, const BuiltinSpace& space, uint64_t limit) {
  const Resolution& res = space.resolution;
  const double chart_volume = plc_volume(plc);
  if (!std::isfinite(chart_volume))
    throw Error("the chart domain's volume is not finite (" + fmt(chart_volume) +
                "); use a bounded domain");
  double tets = static_cast<double>(plc.facets.size());
  if (res.max_volume > 0)
    tets = std::max(tets, kTetsPerVolumeBound * chart_volume / res.max_volume);
  require_memory(tets * kBytesPerTet, limit,
                 "meshing " + fmt(chart_volume) + " of chart volume with max_volume " +
                     fmt(res.max_volume) + " (about " + fmt(tets) + " tets)",
                 "use a larger max_volume");
  // A shell thinner than its boundary facets' edges: TetGen's quality bounds (radius-edge and
  // minimum dihedral) force tets about as thin as the shell all through it, which the bounds
  // above do not see (a 0.001 thick black-hole shell grew to 12 GB in TetGen). Counted with
  // tets of edge twice the thickness, and the shell's true volume (its inscribed polyhedra can
  // enclose almost nothing).
  if (space.domain.kind == Domain::Kind::kShell && res.quality > 0) {
    const double r0 = space.domain.inner_radius, r1 = space.domain.outer_radius;
    const double thickness = r1 - r0;
    const double edge = mean_facet_edge(plc);
    if (thickness < edge) {
      const double shell_volume = 4.0 / 3.0 * M_PI * (r1 * r1 * r1 - r0 * r0 * r0);
      tets = std::max(tets, kTetsPerEdgeBound * shell_volume / regular_tet_volume(2 * thickness));
      require_memory(tets * kBytesPerTet, limit,
                     "meshing a chart shell " + fmt(r0) + ".." + fmt(r1) + " of thickness " +
                         fmt(thickness) + ", far below its boundary facets' edge of " + fmt(edge) +
                         " (TetGen's quality bounds need tets about as thin as the "
                         "shell: about " +
                         fmt(tets) + " tets)",
                     "use a thicker shell");
    }
  }
  if (res.max_edge > 0) {
    const double volume =
        space.metric ? metric_volume(plc, space.metric) : embedded_volume(plc, space.embedding);
    tets = std::max(tets, kTetsPerEdgeBound * volume / regular_tet_volume(res.max_edge));
    require_memory(tets * kBytesPerTet, limit,
                   "meshing " + fmt(volume) + (space.metric ? " of metric" : " of R^4") +
                       " volume with max_edge " + fmt(res.max_edge) + " (about " + fmt(tets) +
                       " tets)",
                   "use a larger max_edge");
  }
}

// TetGen's part is a tenth of the run's peak: with its tets counted, the rest (lift, checks,
// writers) is refused before it allocates.
void require_mesh_memory(const SpaceMesh& mesh, uint64_t limit) {
  const double tets = static_cast<double>(mesh.tets.size());
  require_memory(tets * kBytesPerTet, limit, "the mesh TetGen made (" + fmt(tets) + " tets)",
                 "use a coarser resolution");
}

// Tets per TetGen point: a Delaunay quality mesh has 5-7; the point budget assumes 4, so a mesh
// that fits the bound never meets its budget.
constexpr double kTetsPerPointAtMost = 4;

// The most points TetGen may add (its -S budget) to a mesh of `points` points so that the result
// could still fit `limit` bytes; at least 1, since 0 would mean "no budget" to TetGen.
long point_budget(uint64_t limit, size_t points) {
  const double max_tets = static_cast<double>(limit) / kBytesPerTet;
  const double budget = max_tets / kTetsPerPointAtMost - static_cast<double>(points);
  return static_cast<long>(std::clamp(budget, 1.0, 2e9));
}

// Tets TetGen ends up with per "split" answer of the hook: 6.4-8.3 measured (black hole, thin
// shell, tanh and sine graphs), so progress counts are estimates within about 25%.
constexpr double kTetsPerSplit = 6.5;

// Watches one TetGen call through its refinement hook: about once a second, the tets so far
// (estimated from the hook's split answers) and their rate go to the progress callback. The
// clock is read every 1024 hook calls only.
class RefinementMonitor {
 public:
  RefinementMonitor(const GenerateOptions& options, uint64_t limit)
      : options_(options), limit_(limit) {}
  void begin(size_t tets) {
    start_ = Clock::now();
    last_report_ = 0;
    start_tets_ = static_cast<double>(tets);
    tets_ = start_tets_;
    calls_ = 0;
    splits_ = 0;
    reported_ = false;
  }
  void on_split() { ++splits_; }
  void on_hook_call() {
    if (++calls_ % 1024 != 0 || !wanted()) return;
    const double elapsed = seconds_since(start_);
    if (elapsed - last_report_ < 1.0) return;
    last_report_ = elapsed;
    tets_ = start_tets_ + kTetsPerSplit * static_cast<double>(splits_);
    report(elapsed, false);
  }
  // The last report, with the exact count, only when a report was made during the call.
  void end(size_t tets) {
    if (!reported_) return;
    tets_ = static_cast<double>(tets);
    report(seconds_since(start_), true);
  }

 private:
  bool wanted() const { return !options_.quiet && options_.refinement_progress; }
  void report(double elapsed, bool done) {
    RefinementProgress p;
    p.tets = tets_;
    p.max_tets = static_cast<double>(limit_) / kBytesPerTet;
    p.memory_limit = limit_;
    p.seconds = elapsed;
    p.tets_per_second = elapsed > 0 ? (tets_ - start_tets_) / elapsed : 0;
    p.done = done;
    reported_ = true;
    options_.refinement_progress(p);
  }
  const GenerateOptions& options_;
  uint64_t limit_;
  Clock::time_point start_ = Clock::now();
  double last_report_ = 0, start_tets_ = 0, tets_ = 0;
  long calls_ = 0, splits_ = 0;
  bool reported_ = false;
};

// TetGen spent its point budget: the finished mesh cannot fit the bound, so it is refused now,
// naming how far TetGen got.
void refuse_if_budget_reached(const TetgenStats& stats, const SpaceMesh& mesh, uint64_t limit,
                              bool by_hook) {
  if (!stats.point_budget_reached) return;
  const double tets = static_cast<double>(mesh.tets.size());
  require_memory(
      std::max(tets * kBytesPerTet, static_cast<double>(limit) + 1), limit,
      std::string(by_hook ? "refinement for max_edge/tolerance" : "TetGen's refinement") +
          " was stopped: TetGen's mesh had grown to about " + fmt(tets) + " tets and " +
          std::to_string(mesh.chart.size()) +
          " points (all the memory bound allows), and the finished mesh",
      by_hook ? "use a larger max_edge or tolerance" : "use a coarser resolution");
}

}  // namespace

std::vector<double> tet_deviations(const SpaceMesh& mesh, const Embedding& embedding) {
  std::vector<double> dev(mesh.tets.size(), 0.0);
  if (embedding.linear) return dev;
  parallel_for(
      mesh.tets.size(),
      [&](size_t t) {
        const Tet& v = mesh.tets[t];
        const std::array<Vec3, 4> corners{mesh.chart[v[0]], mesh.chart[v[1]], mesh.chart[v[2]],
                                          mesh.chart[v[3]]};
        const Vec4 e[4] = {mesh.embedding[v[0]], mesh.embedding[v[1]], mesh.embedding[v[2]],
                           mesh.embedding[v[3]]};
        dev[t] = sampled_deviation(corners, e, embedding);
      },
      embedding.thread_safe ? 0 : 1);
  return dev;
}

Embedding space_embedding(const SpaceSpec& spec) {
  return resolve_builtin_space(spec).embedding;
}

Metric space_metric(const SpaceSpec& spec) {
  return resolve_builtin_space(spec).metric;
}

// `spec` with what resolve_builtin_space settled: the parameters (defaults and relative defaults
// included), the domain and resolution where the space takes those settings, and the surface
// files as absolute paths, so that the stored spec does not depend on the working directory or
// on defaults that may change.
static SpaceSpec resolved_spec(const SpaceSpec& spec, const BuiltinSpace& space) {
  SpaceSpec out = spec;
  const SpaceInfo& info = space_info(spec.space);
  auto takes = [&](const char* key) {
    return std::find(info.settings.begin(), info.settings.end(), key) != info.settings.end();
  };
  out.parameters = space.parameters;
  if (takes("domain")) out.domain = format_domain(space.domain);
  const Resolution& res = space.resolution;
  Resolution& r = out.resolution;
  r.max_volume = takes("max_volume") ? res.max_volume : 0;
  r.max_edge = takes("max_edge") ? res.max_edge : 0;
  r.tolerance = takes("tolerance") ? res.tolerance : 0;
  r.quality = res.quality;
  r.min_dihedral = res.min_dihedral;
  r.sphere_subdivisions = takes("sphere_subdivisions") ? res.sphere_subdivisions : -1;
  r.max_refine_passes = res.max_refine_passes;
  auto absolute = [](const std::string& path) {
    return path.empty() ? path : std::filesystem::absolute(path).lexically_normal().string();
  };
  out.outer_surface = absolute(spec.outer_surface);
  for (std::string& inner : out.inner_surfaces) inner = absolute(inner);
  // And what the surfaces held, so a regeneration can tell a changed file from the one meshed. A
  // missing file is left to the surface reader, whose message says so.
  auto hash = [](const std::string& path) {
    return path.empty() || !std::filesystem::is_regular_file(path) ? std::string()
                                                                   : file_content_hash(path);
  };
  out.outer_surface_hash = hash(out.outer_surface);
  out.inner_surface_hashes.clear();
  for (const std::string& inner : out.inner_surfaces)
    out.inner_surface_hashes.push_back(hash(inner));
  return out;
}

// A spec that records its surfaces' hashes (one stored with a mesh) regenerates that mesh only
// from the same files: a changed surface would give another mesh under the same spec.
static void require_unchanged_surfaces(const SpaceSpec& spec) {
  auto require = [](const std::string& file, const std::string& stored) {
    // A missing file is the surface reader's to report.
    if (stored.empty() || !std::filesystem::is_regular_file(file)) return;
    const std::string now = file_content_hash(file);
    if (now != stored)
      throw Error(file + ": the surface changed since the mesh was made (content hash " + now +
                  ", the spec records " + stored +
                  "): regenerating would not give the same mesh; restore the file, or generate "
                  "from a spec without the hash to mesh the new surface");
  };
  require(spec.outer_surface, spec.outer_surface_hash);
  for (size_t i = 0; i < spec.inner_surface_hashes.size() && i < spec.inner_surfaces.size(); ++i)
    require(spec.inner_surfaces[i], spec.inner_surface_hashes[i]);
}

GenerateResult generate_space(const SpaceSpec& spec, const GenerateOptions& options,
                              const SurfaceLoader& load_surface) {
  const auto start = Clock::now();
  auto progress = [&](const std::string& message) {
    if (!options.quiet && options.progress) options.progress(message);
  };
  GenerateResult result;
  const uint64_t memory_limit =
      options.max_memory_bytes ? options.max_memory_bytes : default_memory_limit();
  const SpaceDefinition& definition = space_definition(spec.space);
  require_applicable_settings(spec);
  require_unchanged_surfaces(spec);
  if (!spec.twist.empty() && spec.periodic.empty())
    throw Error("twist turns the glued z faces of a periodic box: give periodic (z or xyz) too");
  // The spec stored with the mesh regenerates it (`spacemesh generate --from`): the values the
  // run resolved (defaults included) where the space takes them, surface files by absolute path.
  SpaceSpec reproducible = spec;
  if (definition.is_recipe()) {
    const ParameterValues parameters = resolve_parameters(spec, definition);
    const ExtrusionResolution resolution = resolve_extrusion_resolution(spec, definition);
    const double tets = definition.estimate_tets(parameters, resolution);
    require_memory(tets * kBytesPerTet, memory_limit,
                   spec.space + " (about " + fmt(tets) + " tets)",
                   "use fewer steps or a lower subdivisions level");
    progress("building extrusion recipe " + spec.space);
    result.mesh = definition.extrude({definition.info, parameters, resolution, options});
  } else if (!spec.periodic.empty()) {
    // A glued box is not given to TetGen: its Kuhn grid is invariant under the lattice, so the
    // glued faces match exactly, which TetGen's refinement could not promise (meshing/periodic.h).
    const BuiltinSpace space = resolve_builtin_space(spec);
    const Resolution& res = space.resolution;
    reproducible = resolved_spec(spec, space);
    const std::array<bool, 3> axes = parse_periodic_axes(spec.periodic);
    const int quarter_turns = parse_twist(spec.twist);
    require_twist_fits(space.domain, axes, quarter_turns);
    const std::array<int, 3> cells =
        periodic_grid_cells(space.domain, axes, res.max_volume, res.max_edge, quarter_turns);
    const double tets = 6.0 * cells[0] * cells[1] * cells[2];
    require_memory(tets * kBytesPerTet, memory_limit, "the periodic box (" + fmt(tets) + " tets)",
                   "use a coarser resolution");
    progress("building the periodic box (" + std::to_string(cells[0]) + " x " +
             std::to_string(cells[1]) + " x " + std::to_string(cells[2]) + " cells)");
    SpaceMesh mesh = periodic_box_mesh(space.domain, axes, cells, quarter_turns);
    lift_vertices(mesh, space.embedding);
    lift_vertex_frames(mesh, space.embedding);
    MeshMetadata& meta = mesh.metadata;
    meta.space = spec.space;
    meta.parameters = space.parameters;
    meta.options["chart"] = space.chart;
    meta.options["domain"] = format_domain(space.domain);
    meta.options["periodic"] = spec.periodic;
    if (quarter_turns != 0) meta.options["twist"] = spec.twist;
    meta.options["periodic_cells"] =
        std::to_string(cells[0]) + "," + std::to_string(cells[1]) + "," + std::to_string(cells[2]);
    if (res.max_volume > 0) meta.options["max_volume"] = fmt(res.max_volume);
    if (res.max_edge > 0) meta.options["max_edge"] = fmt(res.max_edge);
    meta.options["max_deviation"] = "0";
    result.mesh = std::move(mesh);
  } else {
    const BuiltinSpace space = resolve_builtin_space(spec);
    const Resolution& res = space.resolution;
    reproducible = resolved_spec(spec, space);
    const Plc plc = build_plc(space, load_surface);
    require_tetgen_memory(plc, space, memory_limit);
    const bool by_edge = res.max_edge > 0;
    const bool intrinsic = static_cast<bool>(space.metric);
    const bool by_deviation = !intrinsic && res.tolerance > 0 && !space.embedding.linear;
    TetgenOptions tg;
    tg.quality = res.quality;
    tg.min_dihedral = res.min_dihedral;
    tg.max_volume = res.max_volume;
    RefinementMonitor monitor(options, memory_limit);
    // A metric space always refines through the hook, which also splits tets whose lengths are
    // nearly unrealisable.
    const bool by_hook = by_edge || by_deviation || intrinsic;
    if (by_hook)
      tg.unsuitable = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
        monitor.on_hook_call();
        const auto& sp = space.spheres;
        const bool split =
            needs_refinement({clamp_to_hole_spheres(a, sp), clamp_to_hole_spheres(b, sp),
                              clamp_to_hole_spheres(c, sp), clamp_to_hole_spheres(d, sp)},
                             space, res);
        if (split) monitor.on_split();
        return split;
      };
    progress("tetrahedralizing " + spec.space + " (" + std::to_string(plc.facets.size()) +
             " boundary facets)");
    TetgenStats stats;
    tg.max_added_points = point_budget(memory_limit, plc.points.size());
    monitor.begin(0);
    SpaceMesh mesh = tetrahedralize_plc(plc, tg, &stats);
    monitor.end(mesh.tets.size());
    refuse_if_budget_reached(stats, mesh, memory_limit, by_hook);
    require_mesh_memory(mesh, memory_limit);
    mesh.boundary_names = space.boundary_names;
    project_sphere_boundaries(mesh, space.spheres);
    // A metric space gets its geometry as edge lengths below, once the vertices are final.
    if (!intrinsic) lift_vertices(mesh, space.embedding);
    progress("mesh: " + std::to_string(mesh.tets.size()) + " tets");

    // Moving Steiner points onto the true spheres can push a few boundary tets back over the
    // bounds; re-refine (TetGen -r with the same hook) until every tet meets them.
    for (int pass = 0; by_hook && pass < res.max_refine_passes; ++pass) {
      size_t flagged = 0;
      for (const Tet& t : mesh.tets)
        if (needs_refinement(
                {mesh.chart[t[0]], mesh.chart[t[1]], mesh.chart[t[2]], mesh.chart[t[3]]}, space,
                res))
          ++flagged;
      if (flagged == 0) break;
      // Moving points onto a sphere can invert tets smaller than the gap between the sphere and
      // its facets. TetGen -r aborts the whole process (an assertion in insertpoint) on such
      // input, so stop here and let the chart_orientation check name the tets.
      size_t inverted = 0;
      for (size_t t = 0; t < mesh.tets.size(); ++t)
        inverted += chart_volume(mesh, static_cast<int32_t>(t)) <= 0;
      if (inverted > 0) {
        progress("warning: refinement stopped after pass " + std::to_string(pass) + ": " +
                 std::to_string(inverted) +
                 " tets were inverted by moving boundary points onto the true sphere; a larger "
                 "tolerance/max_edge or sphere_subdivisions avoids it");
        break;
      }
      const size_t before = mesh.tets.size();
      tg.max_added_points = point_budget(memory_limit, mesh.chart.size());
      monitor.begin(mesh.tets.size());
      mesh = refine_mesh(mesh, {}, tg, &stats);
      monitor.end(mesh.tets.size());
      refuse_if_budget_reached(stats, mesh, memory_limit, by_hook);
      require_mesh_memory(mesh, memory_limit);
      project_sphere_boundaries(mesh, space.spheres);
      if (!intrinsic) lift_vertices(mesh, space.embedding);
      result.refine_passes = pass + 1;
      progress("refine pass " + std::to_string(pass + 1) + ": " + std::to_string(flagged) +
               " tets were over the bounds after projection; now " +
               std::to_string(mesh.tets.size()) + " tets");
      if (mesh.tets.size() == before) break;  // TetGen can do no more
    }
    if (intrinsic) {
      progress("edge lengths from the metric (" + std::to_string(kMetricQuadraturePoints) +
               "-point Gauss-Legendre per edge)");
      assign_metric_edge_lengths(mesh, space.metric);
    } else {
      lift_vertex_frames(mesh, space.embedding);
    }
    const std::vector<double> dev =
        intrinsic ? std::vector<double>{} : tet_deviations(mesh, space.embedding);
    result.max_deviation = dev.empty() ? 0.0 : *std::max_element(dev.begin(), dev.end());
    if (by_deviation && result.max_deviation > res.tolerance)
      progress("warning: tolerance " + fmt(res.tolerance) + " not met after " +
               std::to_string(res.max_refine_passes) + " passes (max deviation " +
               fmt(result.max_deviation) + ")");

    MeshMetadata& meta = mesh.metadata;
    meta.space = spec.space;
    meta.parameters = space.parameters;
    meta.options["chart"] = space.chart;
    meta.options["domain"] = format_domain(space.domain);
    auto opt = [&](const char* key, double v) {
      if (v > 0) meta.options[key] = fmt(v);
    };
    opt("max_volume", res.max_volume);
    opt("max_edge", res.max_edge);
    opt("tolerance", res.tolerance);
    opt("quality", res.quality);
    opt("min_dihedral", res.min_dihedral);
    if (!intrinsic) meta.options["max_deviation"] = fmt(result.max_deviation);
    if (intrinsic && !space.metric.source.empty()) {
      std::string joined;
      for (const std::string& g : space.metric.source) joined += (joined.empty() ? "" : ";") + g;
      meta.options["metric"] = joined;
    }
    result.tetgen_seconds = stats.seconds;
    result.mesh = std::move(mesh);
  }
  result.mesh.metadata.spec_toml = spec_to_toml(reproducible);
  if (result.mesh.metadata.space.empty()) result.mesh.metadata.space = spec.space;
  if (options.reorder_for_locality) reorder_tets_for_locality(result.mesh);
  const double before_checks = seconds_since(start);
  if (options.run_checks) {
    progress("checking " + std::to_string(result.mesh.tets.size()) + " tets");
    result.checks = check_mesh(result.mesh, options.check_options);
  }
  result.overhead_seconds = before_checks - result.tetgen_seconds;
  return result;
}

}  // namespace spacemesh
