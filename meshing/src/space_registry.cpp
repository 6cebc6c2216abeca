// The space registry: every built-in space and extrusion recipe, each stated once with its
// description, parameters and defaults, default domain, boundaries, builder, tet estimate and
// what the fidelity study needs. Adding a space is one entry here (docs/architecture.md).
#include "space_registry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

// The cameras of the bench frames: inside the shell (black hole r_out = 10, wormhole mouth at
// isotropic radius ~9.5), looking at the centre, so a frame holds rays that lens around the
// throat and rays that fall in.
ViewPoint view_from(double eye_y) {
  return {{0, eye_y, 0.5}, {0, 1, 0}, {0, 0, 1}, 90};
}

// Built member by member: GCC 12 warns about a braced ExtrusionDefaults as "maybe uninitialized".
ExtrusionDefaults extrusion_defaults(int steps, const std::string& spacing, int subdivisions,
                                     int min_subdivisions, int max_subdivisions,
                                     const std::string& subdivision_meaning) {
  ExtrusionDefaults d;
  d.resolution.steps = steps;
  d.resolution.spacing = spacing;
  d.resolution.subdivisions = subdivisions;
  d.min_subdivisions = min_subdivisions;
  d.max_subdivisions = max_subdivisions;
  d.subdivision_meaning = subdivision_meaning;
  return d;
}

std::vector<SpaceDefinition> make_definitions() {
  std::vector<SpaceDefinition> all;
  auto tetgen = [&](SpaceInfo info, std::vector<std::string> settings,
                    std::string default_resolution, ChartSpaceBuilder builder,
                    bool free_parameters = false) {
    SpaceDefinition d;
    d.info = std::move(info);
    d.info.settings = std::move(settings);
    d.info.default_resolution = std::move(default_resolution);
    d.chart_space = std::move(builder);
    d.free_parameters = free_parameters;
    all.push_back(std::move(d));
  };
  auto recipe = [&](SpaceInfo info, ExtrusionDefaults defaults, RecipeBuilder builder,
                    RecipeTetEstimate estimate) {
    SpaceDefinition d;
    d.info = std::move(info);
    d.info.extrusion_recipe = true;
    d.info.settings = {"steps", "spacing", "subdivisions"};
    const ExtrusionResolution& r = defaults.resolution;
    d.info.default_resolution = "steps = " + std::to_string(r.steps) + ", spacing = " + r.spacing +
                                ", subdivisions = " + std::to_string(r.subdivisions);
    d.extrusion = std::move(defaults);
    d.extrude = std::move(builder);
    d.estimate_tets = std::move(estimate);
    all.push_back(std::move(d));
  };
  const std::vector<std::string> outer_inner = {"outer", "inner"};
  const std::vector<std::string> mouths = {"mouth_a", "mouth_b"};
  // What TetGen spaces take: resolution keys, plus a domain where the space does not fix its own.
  // Flat space is linear, so a tolerance has nothing to bound there.
  const std::vector<std::string> radial = {"max_volume",       "quality",   "min_dihedral",
                                           "max_edge",         "tolerance", "sphere_subdivisions",
                                           "max_refine_passes"};
  std::vector<std::string> with_domain = radial;
  with_domain.insert(with_domain.begin(), "domain");
  std::vector<std::string> flat_settings = with_domain;
  flat_settings.erase(std::find(flat_settings.begin(), flat_settings.end(), "tolerance"));
  flat_settings.insert(flat_settings.begin() + 1, {"periodic", "twist"});
  std::vector<std::string> expr_settings = with_domain;
  expr_settings.insert(expr_settings.begin() + 1, {"w", "map"});
  const std::vector<std::string> surfaces_settings = {
      "outer",   "inner",        "w",        "map",       "max_volume",
      "quality", "min_dihedral", "max_edge", "tolerance", "max_refine_passes"};

  // -- TetGen spaces: a chart domain and an embedding ------------------------------------------

  tetgen({"flat",
          "Euclidean space, w = 0: the control case where geodesics are straight lines.",
          "chart = (x, y, z); embedding (x, y, z, 0)",
          {},
          "box:-1,-1,-1,1,1,1",
          {"outer"}},
         flat_settings, "max_volume = domain volume / 3000", flat_chart_space);

  SpaceInfo blackhole{
      "blackhole",
      "Flamm's paraboloid: the spatial slice (t = const) of a Schwarzschild black hole.",
      "chart = areal position p with r_in <= |p| <= r_out; embedding (p, 2 sqrt(rs (|p| - rs)))",
      {{"rs", 1.0, "Schwarzschild radius"},
       {"r_in", 1.0, "inner chart radius (>= rs; default rs, the horizon)", "rs"},
       {"r_out", 10.0, "outer chart radius (default 10 rs)", "rs"}},
      "",
      {"outer", "inner"}};
  // R^4 edge bounds; TetGen's sphere levels follow from them, so tet counts grow unevenly and
  // the study measures order against tets^(-1/3). Chosen so the tet counts grow monotonically.
  // The quick series steps by 1.5x or more in tets^(1/3), above the median's sampling noise.
  // Tolerances are normal distances; the quality mesh before refinement already meets 0.2.
  blackhole.fidelity = {"blackhole",
                        {5.0, 3.5, 1.8, 1.25, 0.9},
                        {0.1, 0.05, 0.03, 0.02, 0.015},
                        {10.0, 3.5, 1.8, 1.25}};
  blackhole.view = view_from(-8);
  tetgen(blackhole, radial, "max_edge = r_out / 8", blackhole_chart_space);

  SpaceInfo blackhole_isotropic{
      "blackhole-isotropic",
      "The black hole's slice outside its horizon (blackhole's space) in the isotropic chart, "
      "which stays regular at the horizon: the wormhole's sheet A cut at the areal radii r_in "
      "and r_out.",
      "isotropic chart: rho = |p| with r(rho) = rho (1 + rs/(4 rho))^2, rho_in <= rho <= rho_out "
      "the sheet-A radii of r_in and r_out (the horizon r = rs is rho = rs/4); embedding "
      "(p/|p| r(rho), 2 sqrt(rs) (sqrt(rho) - rs/(4 sqrt(rho)))), Flamm's paraboloid. The metric "
      "(1 + rs/(4 rho))^4 |dp|^2 is conformally flat and finite on the horizon.",
      {{"rs", 1.0, "Schwarzschild radius"},
       {"r_in", 1.0, "inner areal radius (>= rs; default rs, the horizon)", "rs"},
       {"r_out", 10.0, "outer areal radius (default 10 rs)", "rs"}},
      "",
      outer_inner};
  blackhole_isotropic.fidelity = {"blackhole",
                                  {5.0, 3.5, 1.8, 1.25, 0.9},
                                  {0.1, 0.05, 0.03, 0.02, 0.012},
                                  {10.0, 3.5, 1.8, 1.25},
                                  "isotropic"};
  // At its default mesh (docs/fidelity.md, 1000 rays): exit error median 8.2e-4 rad, p95 0.0146,
  // picture 94.2% within 0.1 deg; smooth-quadratic on the same mesh 1.1e-3, 0.167, 67.6%.
  blackhole_isotropic.connection_default = true;
  tetgen(blackhole_isotropic, radial, "tolerance = 0.012 rs", blackhole_isotropic_chart_space);

  SpaceInfo wormhole{
      "wormhole",
      "Two Flamm sheets glued at the throat r = rs (Einstein-Rosen bridge), with mouths at "
      "areal radius r_out on both sides.",
      "isotropic chart: rho = |p| with r(rho) = rho (1 + rs/(4 rho))^2; the throat is the "
      "sphere rho = rs/4, sheet A is rho > rs/4, sheet B is rho < rs/4; embedding "
      "(p/|p| r(rho), 2 sqrt(rs) (sqrt(rho) - rs/(4 sqrt(rho)))). The chart is conformal "
      "to the space, so tets keep their shape in R^4.",
      {{"rs", 1.0, "Schwarzschild radius (throat areal radius)"},
       {"r_out", 10.0, "areal radius of both mouths", "rs"}},
      "",
      mouths};
  wormhole.view = view_from(-6);
  // 12 seeded rays: exit error median 0.0012 rad, worst 0.039; smooth-quadratic 0.0067, 2.04.
  wormhole.connection_default = true;
  tetgen(wormhole, radial, "tolerance = 0.05 rs", wormhole_chart_space);

  SpaceInfo hypercone{"hypercone",
                      "The hyper-cone w = k |p|: a cone over the 2-sphere, curved everywhere but "
                      "flat along rays from its apex.",
                      "chart = (x, y, z); embedding (x, y, z, k |p|)",
                      {{"k", 1.0, "slope of the cone"}},
                      "shell:0.2,1",
                      outer_inner};
  hypercone.fidelity = {
      "hypercone", {0.45, 0.3, 0.2, 0.16}, {0.03, 0.01, 0.003, 0.001}, {0.6, 0.35, 0.25, 0.2}};
  // 5.5-6.2x smaller median exit error than smooth-quadratic at every resolution (fidelity.md).
  hypercone.connection_default = true;
  tetgen(hypercone, with_domain, "max_volume = domain volume / 4000", hypercone_chart_space);

  tetgen({"expr",
          "Any graph w = f(x, y, z, r; params) or full map to R^4 given as muparser "
          "expressions (w, map) over a box, ball or shell.",
          "chart = (x, y, z); embedding (x, y, z, w) or (X, Y, Z, W) from map",
          {},
          "box:-1,-1,-1,1,1,1",
          outer_inner},
         expr_settings, "tolerance = 0.01", expression_chart_space, /*free_parameters=*/true);

  tetgen({"surfaces",
          "The region bounded by an outer surface and optional inner surfaces (holes), read "
          "with OpenMesh (OFF/OBJ/STL/PLY); optional w embedding, flat by default.",
          "chart = (x, y, z); embedding (x, y, z, w) with w = 0 unless w is given",
          {},
          "",
          {"outer", "inner_1", "..."}},
         surfaces_settings, "none: TetGen's quality mesh of the surfaces", surfaces_chart_space,
         /*free_parameters=*/true);

  // -- Metric spaces: a chart domain and a metric tensor, meshed by edge lengths ----------------
  // (meshing/metric.h). max_edge is measured in the metric, and tolerance bounds the metric's
  // relative variation over a tet (metric_relative_variation), not a deviation from an embedding.

  std::vector<std::string> metric_settings = flat_settings;
  metric_settings.insert(metric_settings.begin() + 1, "metric");
  metric_settings.insert(std::find(metric_settings.begin(), metric_settings.end(), "max_edge") + 1,
                         "tolerance");
  tetgen({"metric",
          "Any Riemannian 3-metric g_ij(x, y, z, r; params) given as six muparser expressions "
          "(metric = g11;g12;g13;g22;g23;g33) over a box, ball or shell; meshed by edge lengths "
          "(5-point Gauss-Legendre), with no embedding.",
          "chart = (x, y, z); ds^2 = g_ij dx^i dx^j; no embedding",
          {},
          "box:-1,-1,-1,1,1,1",
          outer_inner},
         metric_settings, "max_volume = domain volume / 3000", metric_chart_space,
         /*free_parameters=*/true);

  const std::vector<std::string> ball_metric_settings = radial;
  tetgen({"hyperbolic",
          "Hyperbolic space of curvature -1/R^2 in the Poincare ball: a ball of hyperbolic "
          "radius rho about the centre. No embedding in R^4 holds it; it is meshed by edge "
          "lengths.",
          "Poincare ball chart |p| < tanh(rho / (2 R)); ds^2 = 4 R^2 |dp|^2 / (1 - |p|^2)^2; no "
          "embedding",
          {{"R", 1.0, "curvature radius (sectional curvature -1/R^2)"},
           {"rho", 2.0, "hyperbolic radius of the meshed ball (default 2 R)", "R"}},
          "",
          {"outer"}},
         ball_metric_settings, "max_edge = R / 2", hyperbolic_chart_space);
  tetgen({"spherical",
          "The round 3-sphere S^3 of radius R (curvature +1/R^2) in the stereographic chart: the "
          "cap of geodesic radius rho about the chart origin (rho > pi R / 2 holds whole great "
          "circles). Meshed by edge lengths, with no embedding.",
          "stereographic chart |p| < tan(rho / (2 R)), p = 0 the centre of the cap; ds^2 = 4 R^2 "
          "|dp|^2 / (1 + |p|^2)^2; no embedding",
          {{"R", 1.0, "radius of the sphere (sectional curvature +1/R^2)"},
           {"rho", 2.0, "geodesic radius of the meshed cap (default 2 R; under 0.95 pi R)", "R"}},
          "",
          {"outer"}},
         ball_metric_settings, "max_edge = R / 2", spherical_chart_space);
  tetgen(
      {"ellis",
       "The Ellis drainhole (Morris-Thorne wormhole) of throat radius b: ds^2 = dl^2 + (l^2 + "
       "b^2) dOmega^2, two sheets l > 0 and l < 0 joined at the throat l = 0, with mouths at "
       "proper distance l_max from it on both sides. Meshed by edge lengths, with no "
       "embedding.",
       "conformally flat chart: rho = |p| with l = (rho - b^2/rho) / 2, ds^2 = (1 + "
       "b^2/|p|^2)^2 |dp|^2 / 4; the throat is the sphere rho = b, sheet A is rho > b, sheet "
       "B is rho < b (the inversion p -> b^2 p / |p|^2 swaps them); no embedding",
       {{"b", 1.0, "throat radius (areal radius of the throat sphere)"},
        {"l_max", 6.0, "proper radial distance from the throat to each mouth (default 6 b)", "b"}},
       "",
       mouths},
      ball_metric_settings, "max_edge = b", ellis_chart_space);

  tetgen({"kerr-slice",
          "The t = const slice of a Kerr black hole of mass M = rs/2 and spin a (|a| < M) in "
          "Boyer-Lindquist coordinates, outside the outer horizon r_+ = M + sqrt(M^2 - a^2): "
          "ds^2 = rho^2/Delta dr^2 + rho^2 dtheta^2 + Sigma^2/rho^2 sin^2(theta) dphi^2. Meshed "
          "by edge lengths, with no embedding; frame dragging (g_t phi) is not in a spatial "
          "slice.",
          "chart = p with r = |p| the Boyer-Lindquist radius and the polar axis along z, r_in <= "
          "|p| <= r_out; rho^2 = r^2 + a^2 cos^2(theta), Delta = r^2 - rs r + a^2, Sigma^2 = "
          "(r^2 + a^2)^2 - a^2 Delta sin^2(theta); no embedding",
          {{"rs", 1.0, "Schwarzschild radius 2M"},
           {"a", 0.45, "spin (|a| < M = rs/2; default 0.9 M); only a^2 enters the slice", "rs"},
           {"r_in", kerr_slice_default_r_in(1.0, 0.45),
            "inner chart radius (> r_+; default 1.1 r_+ of the given rs and a)"},
           {"r_out", 10.0, "outer chart radius (default 10 rs)", "rs"}},
          "",
          outer_inner},
         ball_metric_settings, "max_edge = r_out / 6", kerr_slice_chart_space);

  // -- Extrusion recipes: a generator, extrusions, clean-up, triangulation ---------------------

  const auto one_sheet = [](const ParameterValues&, const ExtrusionResolution& r) {
    return icosphere_recipe_tets(1, r);
  };
  recipe({"blackhole-extruded",
          "Flamm's paraboloid built by extrusion (dissertation blackhole3d()): an icosphere at "
          "r_out extruded in `steps` layers toward r_in with the Flamm offset w = 2 sqrt(rs (r - "
          "rs)); spacing quadratic crowds the layers at the horizon; subdivisions is the "
          "icosphere level (defaults: 16 steps, quadratic, level 2)",
          "the xyz of each R^4 point, so |p| is the areal radius r; embedding (p, 2 sqrt(rs (|p| "
          "- rs)))",
          {{"rs", 1, "Schwarzschild radius"},
           {"r_in", 1, "inner radius, >= rs (defaults to rs)", "rs"},
           {"r_out", 10, "outer radius (defaults to 10 rs)", "rs"}},
          "",
          {"inner", "outer"}},
         extrusion_defaults(16, "quadratic", 2, 0, 6, "icosphere level"), extrude_blackhole,
         one_sheet);

  recipe({"wormhole-extruded",
          "two Flamm sheets made by extrusion (dissertation section 3.6): an icosphere at r_out "
          "extruded to the throat r = rs at w >= 0, then a second, mirrored extrusion from the "
          "throat back to r_out at w <= 0; one connected mesh without boundary at the throat; "
          "`steps` layers per sheet, spacing quadratic crowds them at the throat, subdivisions "
          "is the icosphere level (defaults: 12 steps, quadratic, level 2)",
          "a shell rs^2/r_out <= |c| <= r_out: sheet B (w <= 0, mouth_b) uses the xyz of the R^4 "
          "point (|c| = r), sheet A (w >= 0, mouth_a) the same point inverted in the throat "
          "sphere (c = p rs^2 / |p|^2); the throat is the sphere |c| = rs",
          {{"rs", 1, "Schwarzschild radius: the throat"},
           {"r_out", 10, "radius of both mouths (defaults to 10 rs)", "rs"}},
          "",
          mouths},
         extrusion_defaults(12, "quadratic", 2, 0, 6, "icosphere level"), extrude_wormhole,
         [](const ParameterValues&, const ExtrusionResolution& r) {
           return icosphere_recipe_tets(2, r);
         });

  recipe({"cubic-wormhole",
          "a tesseract tunnel without its two caps (dissertation Figs. 4.12-4.13): the surface "
          "of the cube of half size `mouth` shrinks in flat space (w = 0) to the throat cube, "
          "which is extruded along w by `length`, then grows back to `mouth` in flat space at w "
          "= length; `steps` layers per flat sheet (the tunnel gets steps * length / (mouth - "
          "throat), at least 1), spacing quadratic crowds the sheets' layers at the throat, "
          "subdivisions is the number of cells per cube side (defaults: 4 steps, linear, 2 "
          "cells)",
          "a cube shell: chart point = (direction on the unit cube, max-norm 1) x rho, where rho "
          "= throat + (mouth - s) on sheet A (s = the layer's cube half size), mouth + w in the "
          "tunnel, mouth + length + (s - throat) on sheet B; mouth_a is the inner cube max-norm "
          "= throat, mouth_b the outer one, max-norm = 2 mouth - throat + length",
          {{"throat", 1, "half size of the throat cube (the tunnel's cross-section)"},
           {"mouth", 3, "half size of both mouth cubes, > throat"},
           {"length", 2, "length of the tunnel along w"}},
          "",
          mouths},
         extrusion_defaults(4, "linear", 2, 1, 64, "cells per cube side"), extrude_cubic_wormhole,
         cubic_wormhole_tets);
  all.back().info.flat_in_pieces = true;

  recipe({"hypercone-extruded",
          "the hyper-cone w = k |p| built by extrusion: an icosphere at r_out extruded toward "
          "r_in with the offset k r; for r_in = 0 the last layer is welded into the apex, giving "
          "a ball with the one boundary \"outer\" (\"inner\" exists only for r_in > 0); spacing "
          "quadratic crowds the layers toward r_in, subdivisions is the icosphere level "
          "(defaults: 8 steps, linear, level 2)",
          "the xyz of each R^4 point (|p| = r); embedding (p, k |p|); a shell r_in <= |p| <= "
          "r_out, or for r_in = 0 a ball with the apex at the origin",
          {{"k", 1, "slope dw/dr of the cone"},
           {"r_in", 0.2,
            "inner radius (the default matches hypercone's shell:0.2,1); 0 welds the apex"},
           {"r_out", 1, "outer radius"}},
          "",
          outer_inner},
         extrusion_defaults(8, "linear", 2, 0, 6, "icosphere level"), extrude_hypercone, one_sheet);
  return all;
}

std::string names_of(const std::vector<ParameterInfo>& parameters) {
  std::string list;
  for (const ParameterInfo& p : parameters) list += (list.empty() ? "" : ", ") + p.name;
  return list;
}

const ParameterInfo* find_parameter(const SpaceInfo& info, const std::string& name) {
  for (const ParameterInfo& p : info.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace

const std::vector<SpaceDefinition>& space_definitions() {
  static const std::vector<SpaceDefinition> all = make_definitions();
  return all;
}

const SpaceDefinition& space_definition(const std::string& name) {
  for (const SpaceDefinition& d : space_definitions())
    if (d.info.name == name) return d;
  std::string names;
  for (const SpaceDefinition& d : space_definitions())
    names += (names.empty() ? "" : ", ") + d.info.name;
  throw Error("unknown space '" + name + "' (known: " + names + ")");
}

const std::vector<SpaceInfo>& list_spaces() {
  static const std::vector<SpaceInfo> all = [] {
    std::vector<SpaceInfo> infos;
    for (const SpaceDefinition& d : space_definitions()) infos.push_back(d.info);
    return infos;
  }();
  return all;
}

const SpaceInfo& space_info(const std::string& name) {
  const SpaceDefinition& d = space_definition(name);
  return list_spaces()[static_cast<size_t>(&d - space_definitions().data())];
}

std::vector<std::string> spaces_with_radial_reference() {
  std::vector<std::string> names;
  for (const SpaceInfo& info : list_spaces())
    if (!info.fidelity.radial_reference.empty()) names.push_back(info.name);
  return names;
}

std::string spaces_help_text() {
  std::ostringstream s;
  s << "Spaces:\n";
  for (const SpaceInfo& info : list_spaces()) {
    s << "  " << info.name << ": " << info.summary << "\n    chart: " << info.chart << "\n";
    for (const ParameterInfo& p : info.parameters)
      s << "    --param " << p.name << "=" << p.default_value << "  " << p.meaning << "\n";
    if (!info.default_domain.empty()) s << "    default domain: " << info.default_domain << "\n";
    if (!info.default_resolution.empty())
      s << "    default resolution: " << info.default_resolution
        << (info.extrusion_recipe ? "" : " (with quality 1.5, min_dihedral 10)") << "\n";
  }
  return s.str();
}

std::vector<std::string> spec_settings_given(const SpaceSpec& spec) {
  const Resolution defaults;
  const Resolution& r = spec.resolution;
  std::vector<std::string> given;
  auto add = [&](bool set, const char* key) {
    if (set) given.push_back(key);
  };
  add(!spec.domain.empty(), "domain");
  add(!spec.periodic.empty(), "periodic");
  add(!spec.twist.empty(), "twist");
  add(!spec.w_expression.empty(), "w");
  add(!spec.map_expressions.empty(), "map");
  add(!spec.metric_expressions.empty(), "metric");
  add(!spec.outer_surface.empty(), "outer");
  add(!spec.inner_surfaces.empty(), "inner");
  add(r.max_volume != defaults.max_volume, "max_volume");
  add(r.quality != defaults.quality, "quality");
  add(r.min_dihedral != defaults.min_dihedral, "min_dihedral");
  add(r.max_edge != defaults.max_edge, "max_edge");
  add(r.tolerance != defaults.tolerance, "tolerance");
  add(r.sphere_subdivisions != defaults.sphere_subdivisions, "sphere_subdivisions");
  add(r.max_refine_passes != defaults.max_refine_passes, "max_refine_passes");
  add(spec.steps != 0, "steps");
  add(!spec.spacing.empty(), "spacing");
  add(spec.subdivisions >= 0, "subdivisions");
  return given;
}

void require_applicable_settings(const SpaceSpec& spec) {
  const SpaceInfo& info = space_info(spec.space);
  for (const std::string& key : spec_settings_given(spec)) {
    if (std::find(info.settings.begin(), info.settings.end(), key) != info.settings.end()) continue;
    std::string list;
    for (const std::string& s : info.settings) list += (list.empty() ? "" : ", ") + s;
    throw Error("space '" + spec.space + "' does not take " + key + " (it takes " + list +
                (info.parameters.empty() ? "" : "; parameters " + names_of(info.parameters)) + ")");
  }
}

ParameterValues resolve_parameters(const SpaceSpec& spec, const SpaceDefinition& definition) {
  const SpaceInfo& info = definition.info;
  for (const auto& [name, value] : spec.parameters) {
    if (!definition.free_parameters && !find_parameter(info, name)) {
      const std::string list = names_of(info.parameters);
      throw Error("space '" + info.name + "' has no parameter '" + name + "'" +
                  (list.empty() ? " (it takes none)" : " (it takes " + list + ")"));
    }
    if (!std::isfinite(value)) throw Error(info.name + ": parameter '" + name + "' must be finite");
  }
  if (definition.free_parameters) return spec.parameters;
  // Parameters that others scale with come first in each entry, so one pass in order resolves.
  ParameterValues values;
  for (const ParameterInfo& p : info.parameters) {
    const auto given = spec.parameters.find(p.name);
    if (given != spec.parameters.end()) {
      values[p.name] = given->second;
    } else if (p.relative_to.empty()) {
      values[p.name] = p.default_value;
    } else {
      const ParameterInfo* base = find_parameter(info, p.relative_to);
      values[p.name] = p.default_value / base->default_value * values.at(p.relative_to);
    }
  }
  return values;
}

std::map<std::string, double> parameter_values(const std::string& space,
                                               const std::map<std::string, double>& given) {
  SpaceSpec spec;
  spec.space = space;
  spec.parameters = given;
  return resolve_parameters(spec, space_definition(space));
}

ExtrusionResolution resolve_extrusion_resolution(const SpaceSpec& spec,
                                                 const SpaceDefinition& definition) {
  const ExtrusionDefaults& d = *definition.extrusion;
  ExtrusionResolution r = d.resolution;
  if (spec.steps != 0) r.steps = spec.steps;
  if (!spec.spacing.empty()) r.spacing = spec.spacing;
  if (spec.subdivisions >= 0) r.subdivisions = spec.subdivisions;
  if (r.steps < 1 || r.steps > 1000)
    throw Error(spec.space + ": steps must be in [1, 1000], got " + std::to_string(r.steps));
  if (r.spacing != "linear" && r.spacing != "quadratic")
    throw Error(spec.space + ": spacing must be \"linear\" or \"quadratic\", got \"" + r.spacing +
                "\"");
  if (r.subdivisions < d.min_subdivisions || r.subdivisions > d.max_subdivisions)
    throw Error(spec.space + ": subdivisions (" + d.subdivision_meaning + ") must be in [" +
                std::to_string(d.min_subdivisions) + ", " + std::to_string(d.max_subdivisions) +
                "], got " + std::to_string(r.subdivisions));
  return r;
}

double icosphere_recipe_tets(int sheets, const ExtrusionResolution& resolution) {
  const double triangles = 20.0 * std::pow(4.0, resolution.subdivisions);
  return 3.0 * triangles * sheets * resolution.steps;
}

double cubic_wormhole_tets(const ParameterValues& values, const ExtrusionResolution& resolution) {
  const double cells = resolution.subdivisions;
  const double triangles = 12.0 * cells * cells;
  double layers = 2.0 * resolution.steps;
  const double throat = values.at("throat"), mouth = values.at("mouth"),
               length = values.at("length");
  // The tunnel gets steps * length / (mouth - throat) layers.
  if (mouth > throat && length > 0)
    layers += std::max(1.0, resolution.steps * length / (mouth - throat));
  return 3.0 * triangles * layers;
}

}  // namespace spacemesh
