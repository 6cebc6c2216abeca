// The generate pipeline: spec -> chart domain (PLC) -> TetGen -> lift to R^4 -> refinement driven
// by R^4 edge length and embedding deviation -> checks.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "builtin_spaces.h"
#include "cgal_adapter.h"
#include "space_registry.h"
#include "spacemesh/meshing/quality.h"
#include "spacemesh/meshing/smooth_data.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/meshing/tetrahedralize.h"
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
  if (res.max_edge > 0) {
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        double sq = 0;
        for (int c = 0; c < 4; ++c) sq += (e[a][c] - e[b][c]) * (e[a][c] - e[b][c]);
        if (sq > res.max_edge * res.max_edge) return true;
      }
  }
  if (res.tolerance > 0 && !embedding.linear)
    return sampled_deviation(corners, e, embedding, res.tolerance) > res.tolerance;
  return false;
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
// TetGen's own resident bytes per tet while it refines (its pools, before spacemesh copies the
// mesh out); a tenth of the whole run's peak, which comes after TetGen.
constexpr double kTetgenBytesPerTet = 150;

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
  if (res.max_edge > 0) {
    const double volume = embedded_volume(plc, space.embedding);
    tets = std::max(tets, kTetsPerEdgeBound * volume / regular_tet_volume(res.max_edge));
    require_memory(tets * kBytesPerTet, limit,
                   "meshing " + fmt(volume) + " of R^4 volume with max_edge " + fmt(res.max_edge) +
                       " (about " + fmt(tets) + " tets)",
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

// Resident memory of this process (Linux /proc); 0 where it cannot be read.
double resident_bytes() {
  long pages = 0, resident = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  const bool ok = std::fscanf(f, "%ld %ld", &pages, &resident) == 2;
  std::fclose(f);
  return ok ? static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGE_SIZE)) : 0;
}

// Stops TetGen's refinement once the memory it has grown by implies a finished mesh over the
// bound. This catches what no estimate can: a tolerance so small that refinement would not end.
// From then on the hook answers "suitable", so TetGen finishes its (bounded) quality pass and
// returns, and generate_space refuses the mesh: throwing through TetGen instead would leak its
// refinement queues (LeakSanitizer found 2.5 MB). Sampled every 1024 "split" answers of the hook,
// so reading /proc costs nothing measurable.
class RefinementGuard {
 public:
  explicit RefinementGuard(uint64_t limit) : limit_(limit), start_(resident_bytes()) {}
  bool stopped() const { return !message_.empty(); }
  void on_split() {
    if (stopped() || ++splits_ % 1024 != 0) return;
    const double tets = (resident_bytes() - start_) / kTetgenBytesPerTet;
    try {
      require_memory(tets * kBytesPerTet, limit_,
                     "refinement for max_edge/tolerance was stopped: TetGen's mesh had grown to "
                     "about " +
                         fmt(tets) + " tets, and the finished mesh",
                     "use a larger max_edge or tolerance");
    } catch (const Error& e) {
      message_ = e.what();
    }
  }
  void throw_if_stopped() const {
    if (stopped()) throw Error(message_);
  }

 private:
  uint64_t limit_;
  double start_;
  long splits_ = 0;
  std::string message_;
};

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
  if (definition.is_recipe()) {
    const ParameterValues parameters = resolve_parameters(spec, definition);
    const ExtrusionResolution resolution = resolve_extrusion_resolution(spec, definition);
    const double tets = definition.estimate_tets(parameters, resolution);
    require_memory(tets * kBytesPerTet, memory_limit,
                   spec.space + " (about " + fmt(tets) + " tets)",
                   "use fewer steps or a lower subdivisions level");
    progress("building extrusion recipe " + spec.space);
    result.mesh = definition.extrude({definition.info, parameters, resolution, options});
  } else {
    const BuiltinSpace space = resolve_builtin_space(spec);
    const Resolution& res = space.resolution;
    const Plc plc = build_plc(space, load_surface);
    require_tetgen_memory(plc, space, memory_limit);
    const bool by_edge = res.max_edge > 0;
    const bool by_deviation = res.tolerance > 0 && !space.embedding.linear;
    TetgenOptions tg;
    tg.quality = res.quality;
    tg.min_dihedral = res.min_dihedral;
    tg.max_volume = res.max_volume;
    RefinementGuard guard(memory_limit);
    if (by_edge || by_deviation)
      tg.unsuitable = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
        if (guard.stopped()) return false;
        const auto& sp = space.spheres;
        const bool split =
            tet_needs_refinement({clamp_to_hole_spheres(a, sp), clamp_to_hole_spheres(b, sp),
                                  clamp_to_hole_spheres(c, sp), clamp_to_hole_spheres(d, sp)},
                                 space.embedding, res);
        if (split) guard.on_split();
        return split;
      };
    progress("tetrahedralizing " + spec.space + " (" + std::to_string(plc.facets.size()) +
             " boundary facets)");
    SpaceMesh mesh = tetrahedralize_plc(plc, tg, &result.tetgen_seconds);
    guard.throw_if_stopped();
    require_mesh_memory(mesh, memory_limit);
    mesh.boundary_names = space.boundary_names;
    project_sphere_boundaries(mesh, space.spheres);
    lift_vertices(mesh, space.embedding);
    progress("mesh: " + std::to_string(mesh.tets.size()) + " tets");

    // Moving Steiner points onto the true spheres can push a few boundary tets back over the
    // bounds; re-refine (TetGen -r with the same hook) until every tet meets them.
    for (int pass = 0; (by_edge || by_deviation) && pass < res.max_refine_passes; ++pass) {
      size_t flagged = 0;
      for (const Tet& t : mesh.tets)
        if (tet_needs_refinement(
                {mesh.chart[t[0]], mesh.chart[t[1]], mesh.chart[t[2]], mesh.chart[t[3]]},
                space.embedding, res))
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
      mesh = refine_mesh(mesh, {}, tg, &result.tetgen_seconds);
      guard.throw_if_stopped();
      require_mesh_memory(mesh, memory_limit);
      project_sphere_boundaries(mesh, space.spheres);
      lift_vertices(mesh, space.embedding);
      result.refine_passes = pass + 1;
      progress("refine pass " + std::to_string(pass + 1) + ": " + std::to_string(flagged) +
               " tets were over the bounds after projection; now " +
               std::to_string(mesh.tets.size()) + " tets");
      if (mesh.tets.size() == before) break;  // TetGen can do no more
    }
    lift_vertex_frames(mesh, space.embedding);
    const std::vector<double> dev = tet_deviations(mesh, space.embedding);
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
    meta.options["max_deviation"] = fmt(result.max_deviation);
    result.mesh = std::move(mesh);
  }
  SpaceSpec reproducible = spec;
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
