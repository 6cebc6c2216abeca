// The extrusion recipes behind recipes.h: black hole, wormhole, cubic wormhole and hyper-cone,
// each written as the modelling sequence of the dissertation (generator -> extrude -> clean-up ->
// triangulate).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "space_registry.h"
#include "spacemesh/meshing/extrude.h"
#include "spacemesh/meshing/recipes.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

namespace {

constexpr const char* kSplitRule = "dompierre: each quad split through its smallest vertex id";

StepDensity density(const std::string& spacing, StepDensity quadratic_density) {
  return spacing == "quadratic" ? quadratic_density : StepDensity::kUniform;
}

std::string number_text(double value) {
  std::string text = format_number(value, 17);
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

// The areal radius |xyz| of an R^4 point.
double xyz_norm(const Vec4& p) {
  return norm(Vec3{p[0], p[1], p[2]});
}
double max_norm3(const Vec3& p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}
double max_norm3(const Vec4& p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}

// Places every lone face's vertex at height offset(|xyz|) along w: the surface the extrusion
// starts from then already lies on the embedded space.
void lift_lone_vertices(ExtrusionModel& model, const OffsetFunction& offset) {
  for (Vec4& p : model.positions) p[3] = offset(xyz_norm(p), 0);
}

void report(const GenerateOptions& options, const std::string& message) {
  if (options.progress && !options.quiet) options.progress(message);
}

// -- blackhole-extruded -------------------------------------------------------------------------

}  // namespace

SpaceMesh extrude_blackhole(const RecipeInput& input) {
  const SpaceInfo& info = input.info;
  const ParameterValues& p = input.parameters;
  const ExtrusionResolution& res = input.resolution;
  const std::string& name = info.name;
  const double rs = p.at("rs");
  const double r_in = p.at("r_in");
  const double r_out = p.at("r_out");
  if (!(rs > 0)) throw Error(name + ": rs must be > 0, got " + number_text(rs));
  if (!(r_in >= rs))
    throw Error(name +
                ": r_in must be >= rs (Flamm's w is not real inside the horizon), got "
                "r_in = " +
                number_text(r_in));
  if (!(r_out > r_in)) throw Error(name + ": r_out must be > r_in, got " + number_text(r_out));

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
  // Boundary ids follow the order names are first given: outer first, so that the ids (outer 0,
  // horizon 1) and hence the render colours are those of the TetGen `blackhole`.
  set_boundary(model, sheet.bottom_faces, "outer");
  set_boundary(model, sheet.top_faces, "inner");
  remove_lone_faces(model);
  SpaceMesh mesh = triangulate(model);
  fill_metadata(mesh, name, p, res, info.chart);
  report(input.options, name + ": " + std::to_string(mesh.tet_count()) + " tets from " +
                            std::to_string(mesh.prisms.prism_vertices.size()) + " prisms");
  return mesh;
}

// -- wormhole-extruded --------------------------------------------------------------------------

SpaceMesh extrude_wormhole(const RecipeInput& input) {
  const SpaceInfo& info = input.info;
  const ParameterValues& p = input.parameters;
  const ExtrusionResolution& res = input.resolution;
  const std::string& name = info.name;
  const double rs = p.at("rs");
  const double r_out = p.at("r_out");
  if (!(rs > 0)) throw Error(name + ": rs must be > 0, got " + number_text(rs));
  if (!(r_out > rs)) throw Error(name + ": r_out must be > rs, got " + number_text(r_out));

  // Sheet B's chart is sheet A's inverted in the throat sphere (rho = rs^2 / r), as in the TetGen
  // `wormhole`'s isotropic chart: sheet A holds the chart radii above rs (a chart point such as
  // (0, -4, 0) is on sheet A in both), and the chart radius falls monotonically from mouth_a
  // through the throat to mouth_b.
  auto inverted = [rs](const Vec3&, const Vec4& q, double) {
    const double r = xyz_norm(q);
    return Vec3{q[0] * rs * rs / (r * r), q[1] * rs * rs / (r * r), q[2] * rs * rs / (r * r)};
  };
  ExtrusionModel model = make_icosphere_model(r_out, res.subdivisions);
  lift_lone_vertices(model, flamm_offset(rs, +1));

  ExtrudeOptions sheet_a;
  sheet_a.steps = res.steps;
  sheet_a.scale = quadratic_scale(rs / r_out, density(res.spacing, StepDensity::kDenseAtEnd));
  sheet_a.offset = flamm_offset(rs, +1);
  sheet_a.chart = chart_from_xyz();
  const ExtrudeResult a = extrude_faces(model, lone_faces(model), sheet_a);

  // The second, mirrored extrusion grows from the throat (the first one's front), so the two
  // sheets share the throat vertices and no boundary is left there.
  ExtrudeOptions sheet_b;
  sheet_b.steps = res.steps;
  sheet_b.scale = quadratic_scale(r_out / rs, density(res.spacing, StepDensity::kDenseAtStart));
  sheet_b.offset = flamm_offset(rs, -1);
  sheet_b.chart = inverted;
  const ExtrudeResult b = extrude_faces(model, a.top_faces, sheet_b);

  set_boundary(model, a.bottom_faces, "mouth_a");
  set_boundary(model, b.top_faces, "mouth_b");
  remove_lone_faces(model);
  SpaceMesh mesh = triangulate(model);
  fill_metadata(mesh, name, p, res, info.chart);
  report(input.options, name + ": " + std::to_string(mesh.tet_count()) + " tets");
  return mesh;
}

// -- cubic-wormhole -----------------------------------------------------------------------------

static int tunnel_steps(int steps, double throat, double mouth, double length) {
  return std::max(1, static_cast<int>(std::lround(steps * length / (mouth - throat))));
}

SpaceMesh extrude_cubic_wormhole(const RecipeInput& input) {
  const SpaceInfo& info = input.info;
  const ParameterValues& p = input.parameters;
  const ExtrusionResolution& res = input.resolution;
  const std::string& name = info.name;
  const double throat = p.at("throat");
  const double mouth = p.at("mouth");
  const double length = p.at("length");
  if (!(throat > 0)) throw Error(name + ": throat must be > 0, got " + number_text(throat));
  if (!(mouth > throat)) throw Error(name + ": mouth must be > throat, got " + number_text(mouth));
  if (!(length > 0)) throw Error(name + ": length must be > 0, got " + number_text(length));

  // Chart: the direction of the vertex on the unit cube surface (max-norm 1) times a radius that
  // grows along the path mouth_a -> throat -> tunnel -> throat -> mouth_b by the distance the
  // cube's half size (or w, in the tunnel) has moved, starting at `throat`.
  auto on_cube = [](const Vec3& base_chart, double radius) {
    return scale(base_chart, radius / max_norm3(base_chart));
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
  fill_metadata(mesh, name, p, res, info.chart);
  mesh.metadata.options["tunnel_steps"] = std::to_string(tunnel.steps);
  report(input.options, name + ": " + std::to_string(mesh.tet_count()) + " tets");
  return mesh;
}

// -- hypercone-extruded -------------------------------------------------------------------------

SpaceMesh extrude_hypercone(const RecipeInput& input) {
  const SpaceInfo& info = input.info;
  const ParameterValues& p = input.parameters;
  const ExtrusionResolution& res = input.resolution;
  const std::string& name = info.name;
  const double k = p.at("k");
  const double r_in = p.at("r_in");
  const double r_out = p.at("r_out");
  if (!(r_out > 0)) throw Error(name + ": r_out must be > 0, got " + number_text(r_out));
  if (!(r_in >= 0 && r_in < r_out))
    throw Error(name + ": r_in must be in [0, r_out), got " + number_text(r_in));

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
  fill_metadata(mesh, name, p, res, info.chart);
  report(input.options, name + ": " + std::to_string(mesh.tet_count()) + " tets");
  return mesh;
}

const std::vector<SpaceInfo>& extrusion_recipes() {
  static const std::vector<SpaceInfo> recipes = [] {
    std::vector<SpaceInfo> infos;
    for (const SpaceInfo& info : list_spaces())
      if (info.extrusion_recipe) infos.push_back(info);
    return infos;
  }();
  return recipes;
}

SpaceMesh build_extrusion_recipe(const SpaceSpec& spec, const GenerateOptions& options) {
  const SpaceDefinition& definition = space_definition(spec.space);
  if (!definition.is_recipe()) {
    std::string names;
    for (const SpaceInfo& info : extrusion_recipes()) names += " " + info.name;
    throw Error("space '" + spec.space + "' is not an extrusion recipe; recipes are" + names);
  }
  const ParameterValues parameters = resolve_parameters(spec, definition);
  const ExtrusionResolution resolution = resolve_extrusion_resolution(spec, definition);
  return definition.extrude({definition.info, parameters, resolution, options});
}

}  // namespace spacemesh
