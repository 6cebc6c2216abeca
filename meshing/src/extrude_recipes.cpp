// The extrusion recipes behind recipes.h: black hole, wormhole, cubic wormhole and hyper-cone,
// each written as the modelling sequence of the dissertation (generator -> extrude -> clean-up ->
// triangulate).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "spacemesh/util/error.h"
#include "spacemesh/meshing/extrude.h"
#include "spacemesh/meshing/recipes.h"

namespace spacemesh {

namespace {

constexpr const char* kBlackhole = "blackhole-extruded";
constexpr const char* kWormhole = "wormhole-extruded";
constexpr const char* kCubicWormhole = "cubic-wormhole";
constexpr const char* kHypercone = "hypercone-extruded";
constexpr const char* kSplitRule = "dompierre: each quad split through its smallest vertex id";

// Steps, spacing and generator level, with the recipe's defaults where the spec leaves them out.
struct ExtrusionResolution {
  int steps;
  std::string spacing;
  int subdivisions;
};

ExtrusionResolution resolve_resolution(const SpaceSpec& spec, ExtrusionResolution defaults,
                                       int max_subdivisions, const char* subdivision_meaning) {
  ExtrusionResolution r = defaults;
  if (spec.steps != 0) r.steps = spec.steps;
  if (!spec.spacing.empty()) r.spacing = spec.spacing;
  if (spec.subdivisions >= 0) r.subdivisions = spec.subdivisions;
  if (r.steps < 1 || r.steps > 1000)
    throw Error(spec.space + ": steps must be in [1, 1000], got " + std::to_string(r.steps));
  if (r.spacing != "linear" && r.spacing != "quadratic")
    throw Error(spec.space + ": spacing must be \"linear\" or \"quadratic\", got \"" + r.spacing +
                "\"");
  const int min_subdivisions = std::string(spec.space) == kCubicWormhole ? 1 : 0;
  if (r.subdivisions < min_subdivisions || r.subdivisions > max_subdivisions)
    throw Error(spec.space + ": subdivisions (" + subdivision_meaning + ") must be in [" +
                std::to_string(min_subdivisions) + ", " + std::to_string(max_subdivisions) +
                "], got " + std::to_string(r.subdivisions));
  return r;
}

// The recipe's parameters: the spec's values over the documented defaults. Unknown names are
// rejected so that a typo does not silently fall back to a default.
std::map<std::string, double> resolve_parameters(const SpaceSpec& spec, const SpaceInfo& info) {
  std::map<std::string, double> values;
  for (const auto& [name, value] : spec.parameters) {
    const bool known = std::any_of(info.parameters.begin(), info.parameters.end(),
                                   [&](const ParameterInfo& p) { return p.name == name; });
    if (!known) {
      std::string list;
      for (const ParameterInfo& p : info.parameters) list += " " + p.name;
      throw Error(spec.space + ": unknown parameter '" + name + "'; it takes" + list);
    }
    if (!std::isfinite(value)) throw Error(spec.space + ": parameter " + name + " must be finite");
    values[name] = value;
  }
  return values;
}

double get(const std::map<std::string, double>& values, const std::string& name, double fallback) {
  auto it = values.find(name);
  return it == values.end() ? fallback : it->second;
}

StepDensity density(const std::string& spacing, StepDensity quadratic_density) {
  return spacing == "quadratic" ? quadratic_density : StepDensity::kUniform;
}

std::string number_text(double value) {
  std::ostringstream s;
  s.precision(17);
  s << value;
  std::string text = s.str();
  // TOML floats need a fraction or exponent; keep the type stable for the parser.
  if (text.find_first_of(".eE") == std::string::npos && text.find("inf") == std::string::npos &&
      text.find("nan") == std::string::npos)
    text += ".0";
  return text;
}

void fill_metadata(SpaceMesh& mesh, const std::string& space,
                   const std::map<std::string, double>& parameters,
                   const ExtrusionResolution& resolution, const std::string& chart) {
  MeshMetadata& m = mesh.metadata;
  m.space = space;
  m.parameters = parameters;
  m.options["steps"] = std::to_string(resolution.steps);
  m.options["spacing"] = resolution.spacing;
  m.options["subdivisions"] = std::to_string(resolution.subdivisions);
  m.options["chart"] = chart;
  m.options["split_rule"] = kSplitRule;
  std::ostringstream toml;
  toml << "space = \"" << space << "\"\n\n[parameters]\n";
  for (const auto& [name, value] : parameters) toml << name << " = " << number_text(value) << "\n";
  toml << "\n[extrusion]\nsteps = " << resolution.steps << "\nspacing = \"" << resolution.spacing
       << "\"\nsubdivisions = " << resolution.subdivisions << "\n";
  m.spec_toml = toml.str();
}

double norm3(const Vec4& p) {
  return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
}
double max_norm3(const Vec3& p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}
double max_norm3(const Vec4& p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}
Vec3 scaled(const Vec3& p, double s) {
  return {p[0] * s, p[1] * s, p[2] * s};
}

// Places every lone face's vertex at height offset(|xyz|) along w: the surface the extrusion
// starts from then already lies on the embedded space.
void lift_lone_vertices(ExtrusionModel& model, const OffsetFunction& offset) {
  for (Vec4& p : model.positions) p[3] = offset(norm3(p), 0);
}

void report(const GenerateOptions& options, const std::string& message) {
  if (options.progress && !options.quiet) options.progress(message);
}

const SpaceInfo& recipe_info(const std::string& name) {
  for (const SpaceInfo& info : extrusion_recipes())
    if (info.name == name) return info;
  throw Error("unknown extrusion recipe '" + name + "'");
}

// -- blackhole-extruded -------------------------------------------------------------------------

SpaceMesh build_blackhole(const SpaceSpec& spec, const GenerateOptions& options) {
  const SpaceInfo& info = recipe_info(kBlackhole);
  std::map<std::string, double> p = resolve_parameters(spec, info);
  const double rs = get(p, "rs", 1);
  const double r_in = get(p, "r_in", rs);
  const double r_out = get(p, "r_out", 10 * rs);
  if (!(rs > 0)) throw Error(spec.space + ": rs must be > 0, got " + number_text(rs));
  if (!(r_in >= rs))
    throw Error(spec.space +
                ": r_in must be >= rs (Flamm's w is not real inside the horizon), got "
                "r_in = " +
                number_text(r_in));
  if (!(r_out > r_in))
    throw Error(spec.space + ": r_out must be > r_in, got " + number_text(r_out));
  p = {{"rs", rs}, {"r_in", r_in}, {"r_out", r_out}};
  const ExtrusionResolution res =
      resolve_resolution(spec, {16, "quadratic", 2}, 6, "icosphere level");

  ExtrusionModel model = make_icosphere_model(r_out, res.subdivisions);
  lift_lone_vertices(model, flamm_offset(rs));
  ExtrudeOptions toward_horizon;
  toward_horizon.steps = res.steps;
  toward_horizon.direction = {0, 0, 0, 1};
  toward_horizon.scale =
      quadratic_scale(r_in / r_out, density(res.spacing, StepDensity::kDenseAtEnd));
  toward_horizon.offset = flamm_offset(rs);
  toward_horizon.chart = chart_from_xyz();
  const ExtrudeResult sheet = extrude_faces(model, lone_faces(model), toward_horizon);
  set_boundary(model, sheet.top_faces, "inner");
  set_boundary(model, sheet.bottom_faces, "outer");
  remove_lone_faces(model);
  SpaceMesh mesh = triangulate(model);
  fill_metadata(mesh, kBlackhole, p, res, info.chart);
  report(options, std::string(kBlackhole) + ": " + std::to_string(mesh.tet_count()) +
                      " tets from " + std::to_string(mesh.prisms.prism_vertices.size()) +
                      " prisms");
  return mesh;
}

// -- wormhole-extruded --------------------------------------------------------------------------

SpaceMesh build_wormhole(const SpaceSpec& spec, const GenerateOptions& options) {
  const SpaceInfo& info = recipe_info(kWormhole);
  std::map<std::string, double> p = resolve_parameters(spec, info);
  const double rs = get(p, "rs", 1);
  const double r_out = get(p, "r_out", 10 * rs);
  if (!(rs > 0)) throw Error(spec.space + ": rs must be > 0, got " + number_text(rs));
  if (!(r_out > rs)) throw Error(spec.space + ": r_out must be > rs, got " + number_text(r_out));
  p = {{"rs", rs}, {"r_out", r_out}};
  const ExtrusionResolution res =
      resolve_resolution(spec, {12, "quadratic", 2}, 6, "icosphere level");

  // Sheet A's chart is sheet B's inverted in the throat sphere (rho = rs^2 / r), so that the chart
  // radius grows monotonically from mouth_a through the throat to mouth_b.
  auto inverted = [rs](const Vec3&, const Vec4& q, double) {
    const double r = norm3(q);
    return Vec3{q[0] * rs * rs / (r * r), q[1] * rs * rs / (r * r), q[2] * rs * rs / (r * r)};
  };
  ExtrusionModel model = make_icosphere_model(r_out, res.subdivisions);
  lift_lone_vertices(model, flamm_offset(rs, +1));
  for (size_t v = 0; v < model.vertex_count(); ++v)
    model.chart[v] = inverted(model.chart[v], model.positions[v], 0);

  ExtrudeOptions sheet_a;
  sheet_a.steps = res.steps;
  sheet_a.scale = quadratic_scale(rs / r_out, density(res.spacing, StepDensity::kDenseAtEnd));
  sheet_a.offset = flamm_offset(rs, +1);
  sheet_a.chart = inverted;
  const ExtrudeResult a = extrude_faces(model, lone_faces(model), sheet_a);

  // The second, mirrored extrusion grows from the throat (the first one's front), so the two
  // sheets share the throat vertices and no boundary is left there.
  ExtrudeOptions sheet_b;
  sheet_b.steps = res.steps;
  sheet_b.scale = quadratic_scale(r_out / rs, density(res.spacing, StepDensity::kDenseAtStart));
  sheet_b.offset = flamm_offset(rs, -1);
  sheet_b.chart = chart_from_xyz();
  const ExtrudeResult b = extrude_faces(model, a.top_faces, sheet_b);

  set_boundary(model, a.bottom_faces, "mouth_a");
  set_boundary(model, b.top_faces, "mouth_b");
  remove_lone_faces(model);
  SpaceMesh mesh = triangulate(model);
  fill_metadata(mesh, kWormhole, p, res, info.chart);
  report(options, std::string(kWormhole) + ": " + std::to_string(mesh.tet_count()) + " tets");
  return mesh;
}

// -- cubic-wormhole -----------------------------------------------------------------------------

int tunnel_steps(int steps, double throat, double mouth, double length) {
  return std::max(1, static_cast<int>(std::lround(steps * length / (mouth - throat))));
}

SpaceMesh build_cubic_wormhole(const SpaceSpec& spec, const GenerateOptions& options) {
  const SpaceInfo& info = recipe_info(kCubicWormhole);
  std::map<std::string, double> p = resolve_parameters(spec, info);
  const double throat = get(p, "throat", 1);
  const double mouth = get(p, "mouth", 3);
  const double length = get(p, "length", 2);
  if (!(throat > 0)) throw Error(spec.space + ": throat must be > 0, got " + number_text(throat));
  if (!(mouth > throat))
    throw Error(spec.space + ": mouth must be > throat, got " + number_text(mouth));
  if (!(length > 0)) throw Error(spec.space + ": length must be > 0, got " + number_text(length));
  p = {{"throat", throat}, {"mouth", mouth}, {"length", length}};
  const ExtrusionResolution res =
      resolve_resolution(spec, {4, "linear", 2}, 64, "cells per cube side");

  // Chart: the direction of the vertex on the unit cube surface (max-norm 1) times a radius that
  // grows along the path mouth_a -> throat -> tunnel -> throat -> mouth_b by the distance the
  // cube's half size (or w, in the tunnel) has moved, starting at `throat`.
  auto on_cube = [](const Vec3& base_chart, double radius) {
    return scaled(base_chart, radius / max_norm3(base_chart));
  };
  ExtrusionModel model = make_cube_model(mouth, res.subdivisions);
  for (Vec3& c : model.chart) c = on_cube(c, throat);

  ExtrudeOptions sheet_a;  // flat, at w = 0: the cube shrinks from the mouth to the throat
  sheet_a.steps = res.steps;
  sheet_a.scale = quadratic_scale(throat / mouth, density(res.spacing, StepDensity::kDenseAtEnd));
  sheet_a.chart = [=](const Vec3& base, const Vec4& q, double) {
    return on_cube(base, throat + (mouth - max_norm3(q)));
  };
  const ExtrudeResult a = extrude_faces(model, lone_faces(model), sheet_a);

  ExtrudeOptions tunnel;  // the throat cube moves along w: the tesseract's side cells
  tunnel.steps = tunnel_steps(res.steps, throat, mouth, length);
  tunnel.direction = {0, 0, 0, 1};
  tunnel.offset = linear_offset(0, length);
  tunnel.chart = [=](const Vec3& base, const Vec4& q, double) {
    return on_cube(base, mouth + q[3]);
  };
  const ExtrudeResult t = extrude_faces(model, a.top_faces, tunnel);

  ExtrudeOptions sheet_b;  // flat, at w = length: the cube grows back to the mouth
  sheet_b.steps = res.steps;
  sheet_b.scale = quadratic_scale(mouth / throat, density(res.spacing, StepDensity::kDenseAtStart));
  sheet_b.chart = [=](const Vec3& base, const Vec4& q, double) {
    return on_cube(base, mouth + length + (max_norm3(q) - throat));
  };
  const ExtrudeResult b = extrude_faces(model, t.top_faces, sheet_b);

  set_boundary(model, a.bottom_faces, "mouth_a");
  set_boundary(model, b.top_faces, "mouth_b");
  remove_lone_faces(model);
  SpaceMesh mesh = triangulate(model);
  fill_metadata(mesh, kCubicWormhole, p, res, info.chart);
  mesh.metadata.options["tunnel_steps"] = std::to_string(tunnel.steps);
  report(options, std::string(kCubicWormhole) + ": " + std::to_string(mesh.tet_count()) + " tets");
  return mesh;
}

// -- hypercone-extruded -------------------------------------------------------------------------

SpaceMesh build_hypercone(const SpaceSpec& spec, const GenerateOptions& options) {
  const SpaceInfo& info = recipe_info(kHypercone);
  std::map<std::string, double> p = resolve_parameters(spec, info);
  const double k = get(p, "k", 1);
  const double r_in = get(p, "r_in", 0.2);
  const double r_out = get(p, "r_out", 1);
  if (!(r_out > 0)) throw Error(spec.space + ": r_out must be > 0, got " + number_text(r_out));
  if (!(r_in >= 0 && r_in < r_out))
    throw Error(spec.space + ": r_in must be in [0, r_out), got " + number_text(r_in));
  p = {{"k", k}, {"r_in", r_in}, {"r_out", r_out}};
  const ExtrusionResolution res = resolve_resolution(spec, {8, "linear", 2}, 6, "icosphere level");

  const OffsetFunction cone = [k](double r, double) { return k * r; };
  ExtrusionModel model = make_icosphere_model(r_out, res.subdivisions);
  lift_lone_vertices(model, cone);
  ExtrudeOptions inward;
  inward.steps = res.steps;
  inward.scale = quadratic_scale(r_in / r_out, density(res.spacing, StepDensity::kDenseAtEnd));
  inward.offset = cone;
  inward.chart = chart_from_xyz();
  const ExtrudeResult sheet = extrude_faces(model, lone_faces(model), inward);
  set_boundary(model, sheet.bottom_faces, "outer");
  if (r_in > 0) {
    set_boundary(model, sheet.top_faces, "inner");
  } else {
    // The last layer has shrunk onto the apex: weld it there, which turns each last prism into the
    // tet over its bottom triangle.
    weld_vertices(model, sheet.top_vertices, {0, 0, 0, 0}, {0, 0, 0});
  }
  remove_lone_faces(model);
  SpaceMesh mesh = triangulate(model);
  fill_metadata(mesh, kHypercone, p, res, info.chart);
  report(options, std::string(kHypercone) + ": " + std::to_string(mesh.tet_count()) + " tets");
  return mesh;
}

}  // namespace

const std::vector<SpaceInfo>& extrusion_recipes() {
  static const std::vector<SpaceInfo> recipes = {
      {kBlackhole,
       "Flamm's paraboloid built by extrusion (dissertation blackhole3d()): an icosphere at r_out "
       "extruded in --steps layers toward r_in with the Flamm offset w = 2 sqrt(rs (r - rs)); "
       "--spacing quadratic crowds the layers at the horizon; --subdivisions is the icosphere "
       "level (defaults: 16 steps, quadratic, level 2)",
       "the xyz of each R^4 point, so |p| is the areal radius r; embedding (p, 2 sqrt(rs (|p| - "
       "rs)))",
       {{"rs", 1, "Schwarzschild radius"},
        {"r_in", 1, "inner radius, >= rs (defaults to rs)"},
        {"r_out", 10, "outer radius (defaults to 10 rs)"}},
       "",
       {"inner", "outer"}},
      {kWormhole,
       "two Flamm sheets made by extrusion (dissertation section 3.6): an icosphere at r_out "
       "extruded to the throat r = rs at w >= 0, then a second, mirrored extrusion from the throat "
       "back to r_out at w <= 0; one connected mesh without boundary at the throat; --steps "
       "layers per sheet, --spacing quadratic crowds them at the throat, --subdivisions is the "
       "icosphere level (defaults: 12 steps, quadratic, level 2)",
       "a shell rs^2/r_out <= |c| <= r_out: sheet B (w <= 0, mouth_b) uses the xyz of the R^4 "
       "point (|c| = r), sheet A (w >= 0, mouth_a) the same point inverted in the throat sphere "
       "(c = p rs^2 / |p|^2); the throat is the sphere |c| = rs",
       {{"rs", 1, "Schwarzschild radius: the throat"},
        {"r_out", 10, "radius of both mouths (defaults to 10 rs)"}},
       "",
       {"mouth_a", "mouth_b"}},
      {kCubicWormhole,
       "a tesseract tunnel without its two caps (dissertation Figs. 4.12-4.13): the surface of "
       "the cube of half size `mouth` shrinks in flat space (w = 0) to the throat cube, which is "
       "extruded along w by `length`, then grows back to `mouth` in flat space at w = length; "
       "--steps layers per flat sheet (the tunnel gets steps * length / (mouth - throat), at "
       "least 1), --spacing quadratic crowds the sheets' layers at the throat, --subdivisions is "
       "the number of cells per cube side (defaults: 4 steps, linear, 2 cells)",
       "a cube shell: chart point = (direction on the unit cube, max-norm 1) x rho, where rho = "
       "throat + (mouth - s) on sheet A (s = the layer's cube half size), mouth + w in the "
       "tunnel, mouth + length + (s - throat) on sheet B; mouth_a is the inner cube max-norm = "
       "throat, mouth_b the outer one, max-norm = 2 mouth - throat + length",
       {{"throat", 1, "half size of the throat cube (the tunnel's cross-section)"},
        {"mouth", 3, "half size of both mouth cubes, > throat"},
        {"length", 2, "length of the tunnel along w"}},
       "",
       {"mouth_a", "mouth_b"}},
      {kHypercone,
       "the hyper-cone w = k |p| built by extrusion: an icosphere at r_out extruded toward r_in "
       "with the offset k r; for r_in = 0 the last layer is welded into the apex, giving a ball "
       "with the one boundary \"outer\" (\"inner\" exists only for r_in > 0); "
       "--spacing quadratic crowds the layers toward r_in, --subdivisions is the icosphere "
       "level (defaults: 8 steps, linear, level 2)",
       "the xyz of each R^4 point (|p| = r); embedding (p, k |p|); a shell r_in <= |p| <= r_out, "
       "or for r_in = 0 a ball with the apex at the origin",
       {{"k", 1, "slope dw/dr of the cone"},
        {"r_in", 0.2,
         "inner radius (the default matches hypercone's shell:0.2,1); 0 welds the apex"},
        {"r_out", 1, "outer radius"}},
       "",
       {"outer", "inner"}},
  };
  return recipes;
}

SpaceMesh build_extrusion_recipe(const SpaceSpec& spec, const GenerateOptions& options) {
  if (spec.space == kBlackhole) return build_blackhole(spec, options);
  if (spec.space == kWormhole) return build_wormhole(spec, options);
  if (spec.space == kCubicWormhole) return build_cubic_wormhole(spec, options);
  if (spec.space == kHypercone) return build_hypercone(spec, options);
  std::string names;
  for (const SpaceInfo& info : extrusion_recipes()) names += " " + info.name;
  throw Error("unknown extrusion recipe '" + spec.space + "'; recipes are" + names);
}

}  // namespace spacemesh
