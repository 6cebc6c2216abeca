// The built-in TetGen spaces' builders (named by space_registry.cpp): chart domains, embeddings
// and default resolutions.
#include "builtin_spaces.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "space_registry.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw Error(message);
}

// The Jacobian of a graph (x, y, z, w(x, y, z)): the chart axes plus the gradient in w.
std::array<Vec4, 3> graph_jacobian(const Vec3& gradient) {
  return {Vec4{1, 0, 0, gradient[0]}, Vec4{0, 1, 0, gradient[1]}, Vec4{0, 0, 1, gradient[2]}};
}

std::string number(double v) {
  return format_number(v, 12);
}

Domain domain_or_default(const SpaceSpec& spec) {
  return parse_domain(spec.domain.empty() ? space_info(spec.space).default_domain : spec.domain,
                      "domain");
}

double domain_volume(const Domain& d) {
  switch (d.kind) {
    case Domain::Kind::kBox:
      return (d.box_max[0] - d.box_min[0]) * (d.box_max[1] - d.box_min[1]) *
             (d.box_max[2] - d.box_min[2]);
    case Domain::Kind::kBall:
      return 4.0 / 3.0 * M_PI * std::pow(d.outer_radius, 3);
    case Domain::Kind::kShell:
      return 4.0 / 3.0 * M_PI * (std::pow(d.outer_radius, 3) - std::pow(d.inner_radius, 3));
    case Domain::Kind::kSurfaces:
      return 0;
  }
  return 0;
}

// Shell and ball domains have their boundaries on chart spheres; ids 0 = outer, 1 = inner.
void plan_domain_spheres(BuiltinSpace& s) {
  if (s.domain.kind == Domain::Kind::kBall || s.domain.kind == Domain::Kind::kShell)
    s.spheres.push_back({0, s.domain.outer_radius, s.domain.outer_radius});
  if (s.domain.kind == Domain::Kind::kShell)
    s.spheres.push_back({1, s.domain.inner_radius, s.domain.inner_radius, true});
  s.boundary_names = {"outer"};
  if (s.domain.kind == Domain::Kind::kShell) s.boundary_names.push_back("inner");
}

bool resolution_given(const Resolution& r) {
  return r.max_volume > 0 || r.max_edge > 0 || r.tolerance > 0;
}

// Without any bound the domain is cut into about `tets` tets.
void default_volume(BuiltinSpace& s, double tets) {
  if (!resolution_given(s.resolution)) {
    const double v = domain_volume(s.domain);
    require(std::isfinite(v),
            "the chart domain's volume is not finite (" + number(v) + "); use a bounded domain");
    if (v > 0) s.resolution.max_volume = v / tets;
  }
}

ExpressionSpec expression_of(const SpaceSpec& spec) {
  ExpressionSpec e;
  e.parameters = spec.parameters;
  if (!spec.map_expressions.empty()) {
    require(spec.map_expressions.size() == 4, "map needs four expressions X;Y;Z;W, got " +
                                                  std::to_string(spec.map_expressions.size()));
    for (int c = 0; c < 4; ++c) e.components[c] = spec.map_expressions[c];
  } else {
    e.w = spec.w_expression;
  }
  return e;
}

// Sheet A's isotropic radius of the areal radius r >= rs: rho (1 + rs/(4 rho))^2 = r, i.e.
// rho^2 - (r - rs/2) rho + rs^2/16 = 0, the larger root (sheet B's is its inversion rs^2/(16 rho)).
double isotropic_radius_of_areal(double r, double rs) {
  const double b = r - rs / 2.0;
  return 0.5 * (b + std::sqrt(std::max(0.0, b * b - rs * rs / 4.0)));
}

// Schwarzschild's spatial slice in the isotropic chart, rho = |p|: r(rho) = rho (1 + rs/(4 rho))^2
// and the embedding (p/|p| r(rho), w(rho)) with w = 2 sqrt(rs) (sqrt(rho) - rs / (4 sqrt(rho))),
// Flamm's paraboloid on sheet A (rho >= rs/4), its mirror w < 0 on sheet B. The map is smooth
// through the throat rho = rs/4, where the areal chart's w = 2 sqrt(rs (r - rs)) is not.
Embedding isotropic_schwarzschild_embedding(double rs, bool with_normal) {
  Embedding e;
  e.map = [rs](const Vec3& p) {
    const double rho = norm(p);
    const double areal = rho * std::pow(1.0 + rs / (4.0 * rho), 2);
    const double w = 2.0 * std::sqrt(rs) * (std::sqrt(rho) - rs / (4.0 * std::sqrt(rho)));
    const double scale = areal / rho;
    return Vec4{p[0] * scale, p[1] * scale, p[2] * scale, w};
  };
  // d(s(rho) p) = s I + s'(rho) p p^T / rho and grad w = w'(rho) p / rho, with
  // s = (1 + rs/(4 rho))^2 and w = 2 sqrt(rs) (sqrt(rho) - rs / (4 sqrt(rho))).
  e.jacobian = [rs](const Vec3& p) {
    const double rho = norm(p);
    const double q = 1.0 + rs / (4.0 * rho);
    const double scale = q * q;
    const double scale_slope = -q * rs / (2.0 * rho * rho);
    const double w_slope =
        std::sqrt(rs) * (1.0 / std::sqrt(rho) + rs / (4.0 * rho * std::sqrt(rho)));
    std::array<Vec4, 3> columns{};
    for (int axis = 0; axis < 3; ++axis) {
      for (int c = 0; c < 3; ++c)
        columns[axis][c] = (c == axis ? scale : 0.0) + scale_slope * p[c] * p[axis] / rho;
      columns[axis][3] = w_slope * p[axis] / rho;
    }
    return columns;
  };
  if (with_normal) {
    // In the (r, w) plane the profile's tangent is (r', w') = (1 + q) (1 - q, sqrt(rs / rho))
    // with q = rs / (4 rho), of length (1 + q)^2 (as rs / rho = 4 q); the unit normal
    // (-w', r') / |.| = (-sqrt(rs / rho) rhat, 1 - q) / (1 + q) is the horizontal -rhat at the
    // throat and oriented as normal_of_jacobian (the map keeps the chart's orientation there).
    e.normal = [rs](const Vec3& p) {
      const double rho = norm(p);
      const double q = rs / (4.0 * rho);
      const double radial = -std::sqrt(rs / rho) / ((1.0 + q) * rho);
      return Vec4{radial * p[0], radial * p[1], radial * p[2], (1.0 - q) / (1.0 + q)};
    };
  }
  return e;
}
}  // namespace

void flat_chart_space(const SpaceSpec& spec, const ParameterValues&, BuiltinSpace& s) {
  s.domain = domain_or_default(spec);
  plan_domain_spheres(s);
  s.embedding.map = [](const Vec3& p) { return Vec4{p[0], p[1], p[2], 0.0}; };
  s.embedding.jacobian = [](const Vec3&) { return graph_jacobian({0, 0, 0}); };
  s.embedding.linear = true;
  default_volume(s, 3000);
}

void blackhole_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double rs = values.at("rs");
  const double r_in = values.at("r_in");
  const double r_out = values.at("r_out");
  require(rs > 0, "blackhole: rs must be > 0, got " + number(rs));
  require(r_in >= rs, "blackhole: r_in must be >= rs (" + number(rs) + "), got " + number(r_in));
  require(r_out > r_in, "blackhole: r_out must be > r_in, got " + number(r_out));
  require(spec.domain.empty(),
          "blackhole fixes its own domain (the shell r_in..r_out); set the parameters r_in and "
          "r_out instead of a domain");
  s.domain.kind = Domain::Kind::kShell;
  s.domain.inner_radius = r_in;
  s.domain.outer_radius = r_out;
  s.boundary_names = {"outer", "inner"};
  s.spheres = {{0, r_out, r_out, false}, {1, r_in, r_in, true}};
  s.embedding.map = [rs](const Vec3& p) {
    const double r = norm(p);
    return Vec4{p[0], p[1], p[2], 2.0 * std::sqrt(rs * std::max(0.0, r - rs))};
  };
  // w = 2 sqrt(rs (r - rs)): grad w = sqrt(rs / (r - rs)) p / r, unbounded at the horizon,
  // where the normal (-sqrt(rs / r) p / r, sqrt((r - rs) / r)) is still defined.
  s.embedding.jacobian = [rs](const Vec3& p) {
    const double r = norm(p);
    const double slope = std::sqrt(rs / (r - rs)) / r;
    return graph_jacobian({slope * p[0], slope * p[1], slope * p[2]});
  };
  s.embedding.normal = [rs](const Vec3& p) {
    const double r = norm(p);
    const double radial = -std::sqrt(rs / r) / r;
    return Vec4{radial * p[0], radial * p[1], radial * p[2], std::sqrt(std::max(0.0, r - rs) / r)};
  };
  if (!resolution_given(s.resolution)) s.resolution.max_edge = r_out / 8.0;
}

void wormhole_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double rs = values.at("rs");
  const double r_out = values.at("r_out");
  require(rs > 0, "wormhole: rs must be > 0, got " + number(rs));
  require(r_out > rs, "wormhole: r_out must be > rs, got " + number(r_out));
  require(spec.domain.empty(),
          "wormhole fixes its own domain; set the parameter r_out instead of a domain");
  // Isotropic radius of the mouth on sheet A; sheet B's mouth is its inversion.
  const double rho_a = isotropic_radius_of_areal(r_out, rs);
  const double rho_b = rs * rs / (16.0 * rho_a);
  s.domain.kind = Domain::Kind::kShell;
  s.domain.inner_radius = rho_b;
  s.domain.outer_radius = rho_a;
  s.boundary_names = {"mouth_a", "mouth_b"};
  s.spheres = {{0, rho_a, r_out, false}, {1, rho_b, r_out, true}};
  s.embedding = isotropic_schwarzschild_embedding(rs, /*with_normal=*/false);
  s.chart +=
      " Mouth radii in the chart: rho_a = " + number(rho_a) + ", rho_b = " + number(rho_b) + ".";
  // Error-driven by default (SpaceInfo::default_resolution): small tets at the throat, where the
  // space bends most, instead of a uniform edge that over-refines the flat mouths.
  if (!resolution_given(s.resolution)) s.resolution.tolerance = 0.05 * rs;
}

void blackhole_isotropic_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                                     BuiltinSpace& s) {
  const double rs = values.at("rs");
  const double r_in = values.at("r_in");
  const double r_out = values.at("r_out");
  require(rs > 0 && std::isfinite(rs),
          "blackhole-isotropic: rs must be finite and > 0, got " + number(rs));
  require(r_in >= rs, "blackhole-isotropic: r_in (areal) must be >= rs (" + number(rs) + "), got " +
                          number(r_in));
  require(r_out > r_in && std::isfinite(r_out),
          "blackhole-isotropic: r_out must be finite and > r_in (" + number(r_in) + "), got " +
              number(r_out));
  require(spec.domain.empty(),
          "blackhole-isotropic fixes its own domain (the shell between the areal radii r_in and "
          "r_out); set the parameters r_in and r_out instead of a domain");
  // Sheet A of the wormhole's chart, cut at the areal radii: the horizon r_in = rs is the throat
  // rho = rs/4, where this chart (unlike the areal one) and its metric are regular.
  const double rho_in = isotropic_radius_of_areal(r_in, rs);
  const double rho_out = isotropic_radius_of_areal(r_out, rs);
  s.domain.kind = Domain::Kind::kShell;
  s.domain.inner_radius = rho_in;
  s.domain.outer_radius = rho_out;
  s.boundary_names = {"outer", "inner"};
  s.spheres = {{0, rho_out, r_out, false}, {1, rho_in, r_in, true}};
  s.embedding = isotropic_schwarzschild_embedding(rs, /*with_normal=*/true);
  s.chart += " Shell radii in the chart: rho_in = " + number(rho_in) +
             ", rho_out = " + number(rho_out) + ".";
  // Error-driven by default, as the wormhole: small tets at the horizon, where the space bends
  // most. 0.012 rs gives 98117 tets at the defaults, beside blackhole's 94737 (max_edge 1.25).
  if (!resolution_given(s.resolution)) s.resolution.tolerance = 0.012 * rs;
}

void hypercone_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double k = values.at("k");
  s.domain = domain_or_default(spec);
  require(s.domain.kind != Domain::Kind::kBox,
          "hypercone: the domain must be ball:R or shell:R0,R1, got '" + spec.domain + "'");
  plan_domain_spheres(s);
  s.embedding.map = [k](const Vec3& p) { return Vec4{p[0], p[1], p[2], k * norm(p)}; };
  // grad w = k p / |p|, undefined at the apex p = 0 (NaN there: no normal, no Jacobian).
  s.embedding.jacobian = [k](const Vec3& p) {
    const double r = norm(p);
    const double slope = r > 0 ? k / r : std::numeric_limits<double>::quiet_NaN();
    return graph_jacobian({slope * p[0], slope * p[1], slope * p[2]});
  };
  default_volume(s, 4000);
}

void expression_chart_space(const SpaceSpec& spec, const ParameterValues&, BuiltinSpace& s) {
  const ExpressionSpec e = expression_of(spec);
  require(!e.w.empty() || !spec.map_expressions.empty(),
          "space 'expr' needs an embedding: w (w = f(x, y, z, r)) or map (X;Y;Z;W)");
  s.domain = domain_or_default(spec);
  s.embedding = make_expression_embedding(e);
  plan_domain_spheres(s);
  // Error-driven by default (SpaceInfo::default_resolution): a volume bound alone places no
  // vertex near a bump's peak (a 0.5 high bump came out 0.454 high).
  if (!resolution_given(s.resolution)) s.resolution.tolerance = 0.01;
}

void surfaces_chart_space(const SpaceSpec& spec, const ParameterValues&, BuiltinSpace& s) {
  const ExpressionSpec e = expression_of(spec);
  require(!spec.outer_surface.empty(), "space 'surfaces' needs an outer surface file (outer)");
  s.domain.kind = Domain::Kind::kSurfaces;
  s.domain.surface_files.push_back(spec.outer_surface);
  for (const std::string& f : spec.inner_surfaces) s.domain.surface_files.push_back(f);
  if (e.w.empty() && spec.map_expressions.empty()) {
    s.embedding.map = [](const Vec3& p) { return Vec4{p[0], p[1], p[2], 0.0}; };
    s.embedding.linear = true;
  } else {
    s.embedding = make_expression_embedding(e);
  }
  s.boundary_names = {"outer"};
  for (size_t i = 0; i < spec.inner_surfaces.size(); ++i)
    s.boundary_names.push_back("inner_" + std::to_string(i + 1));
}

void metric_chart_space(const SpaceSpec& spec, const ParameterValues&, BuiltinSpace& s) {
  require(!spec.metric_expressions.empty(),
          "space 'metric' needs a metric: six expressions g11;g12;g13;g22;g23;g33");
  s.domain = domain_or_default(spec);
  s.metric = make_expression_metric(spec.metric_expressions, spec.parameters);
  plan_domain_spheres(s);
  // A sphere's subdivision level follows its size in the metric: its chart radius times the
  // tangential scale sqrt(g22) at one of its points (exact for conformally flat, radial metrics).
  for (SpherePlan& sphere : s.spheres) {
    try {
      const MetricComponents g = s.metric.tensor({sphere.chart_radius, 0, 0});
      if (std::isfinite(g[3]) && g[3] > 0)
        sphere.areal_radius = sphere.chart_radius * std::sqrt(g[3]);
    } catch (const Error&) {
      // Left at the chart radius; assign_metric_edge_lengths names the point later.
    }
  }
  default_volume(s, 3000);
}

void hyperbolic_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double R = values.at("R");
  const double rho = values.at("rho");
  require(R > 0 && std::isfinite(R), "hyperbolic: R must be > 0, got " + number(R));
  require(rho > 0 && std::isfinite(rho), "hyperbolic: rho must be > 0, got " + number(rho));
  require(spec.domain.empty(),
          "hyperbolic fixes its own domain (the Poincare ball of hyperbolic radius rho); set the "
          "parameter rho instead of a domain");
  // A point at hyperbolic distance rho from the centre sits at |p| = tanh(rho / (2 R)).
  const double chart_radius = std::tanh(rho / (2 * R));
  require(chart_radius < 1 - 1e-12,
          "hyperbolic: rho / R = " + number(rho / R) +
              " puts the ball's boundary at the chart's ideal sphere |p| = 1; use a smaller rho");
  s.domain.kind = Domain::Kind::kBall;
  s.domain.outer_radius = chart_radius;
  s.boundary_names = {"outer"};
  // The boundary sphere's own radius (its area is 4 pi (R sinh(rho / R))^2) sets its level.
  s.spheres = {{0, chart_radius, R * std::sinh(rho / R), false}};
  s.metric.tensor = [R](const Vec3& p) {
    const double q = 1 - (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double f = q > 0 ? 4 * R * R / (q * q) : std::numeric_limits<double>::quiet_NaN();
    return MetricComponents{f, 0, 0, f, 0, f};
  };
  if (!resolution_given(s.resolution)) s.resolution.max_edge = R / 2;
}

void spherical_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double R = values.at("R");
  const double rho = values.at("rho");
  require(R > 0 && std::isfinite(R), "spherical: R must be > 0, got " + number(R));
  require(rho > 0 && std::isfinite(rho), "spherical: rho must be > 0, got " + number(rho));
  require(spec.domain.empty(),
          "spherical fixes its own domain (the cap of geodesic radius rho about the chart "
          "origin); set the parameter rho instead of a domain");
  // Stereographic from the antipode of the centre: a point at geodesic distance rho from the
  // centre sits at |p| = tan(rho / (2 R)); rho = pi R is the antipode itself, at infinity.
  const double kPi = 3.14159265358979323846;
  require(rho < 0.95 * kPi * R,
          "spherical: rho / R = " + number(rho / R) +
              " must be under 0.95 pi (the antipode of the centre is at chart infinity, and the "
              "chart stretches without bound toward it); use a smaller rho");
  const double chart_radius = std::tan(rho / (2 * R));
  s.domain.kind = Domain::Kind::kBall;
  s.domain.outer_radius = chart_radius;
  s.boundary_names = {"outer"};
  // The boundary sphere's own radius (its area is 4 pi (R sin(rho / R))^2) sets its level.
  s.spheres = {{0, chart_radius, R * std::sin(rho / R), false}};
  s.metric.tensor = [R](const Vec3& p) {
    const double q = 1 + (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double f = 4 * R * R / (q * q);
    return MetricComponents{f, 0, 0, f, 0, f};
  };
  if (!resolution_given(s.resolution)) s.resolution.max_edge = R / 2;
}

void ellis_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double b = values.at("b");
  const double l_max = values.at("l_max");
  require(b > 0 && std::isfinite(b),
          "ellis: b (throat radius) must be a finite number > 0, got " + number(b));
  require(l_max > 0 && std::isfinite(l_max),
          "ellis: l_max (proper distance from the throat to each mouth) must be a finite number "
          "> 0, got " +
              number(l_max));
  require(spec.domain.empty(),
          "ellis fixes its own domain (the shell between the two mouths); set the parameter "
          "l_max instead of a domain");
  // ds^2 = dl^2 + (l^2 + b^2) dOmega^2 with l = (rho - b^2/rho) / 2 is conformally flat:
  // ds^2 = (1 + b^2/|p|^2)^2 |dp|^2 / 4. The throat l = 0 is |p| = b; l = l_max solves
  // rho^2 - 2 l_max rho - b^2 = 0, and sheet B's mouth (l = -l_max) is its inversion b^2 / rho.
  const double rho_a = l_max + std::sqrt(l_max * l_max + b * b);
  const double rho_b = b * b / rho_a;
  require(rho_b > 1e-9 * rho_a,
          "ellis: l_max / b = " + number(l_max / b) +
              " spans more than nine decades of chart radius; use a smaller l_max or a larger b");
  s.domain.kind = Domain::Kind::kShell;
  s.domain.inner_radius = rho_b;
  s.domain.outer_radius = rho_a;
  s.boundary_names = {"mouth_a", "mouth_b"};
  // Both mouths are spheres of areal radius sqrt(l_max^2 + b^2); that sets their levels.
  const double mouth_radius = std::sqrt(l_max * l_max + b * b);
  s.spheres = {{0, rho_a, mouth_radius, false}, {1, rho_b, mouth_radius, true}};
  s.metric.tensor = [b](const Vec3& p) {
    const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    const double q = r2 > 0 ? 0.5 * (1 + b * b / r2) : std::numeric_limits<double>::quiet_NaN();
    const double f = q * q;
    return MetricComponents{f, 0, 0, f, 0, f};
  };
  if (!resolution_given(s.resolution)) s.resolution.max_edge = b;
}

double kerr_outer_horizon(double rs, double a) {
  const double M = rs / 2;
  return M + std::sqrt(std::max(0.0, M * M - a * a));
}

double kerr_slice_default_r_in(double rs, double a) {
  return kKerrSliceInnerMargin * kerr_outer_horizon(rs, a);
}

void kerr_slice_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& s) {
  const double rs = values.at("rs");
  const double a = values.at("a");
  require(rs > 0, "kerr-slice: rs (= 2M) must be > 0, got " + number(rs));
  require(std::abs(a) < rs / 2, "kerr-slice: |a| must be < M = rs/2 = " + number(rs / 2) +
                                    " (|a| >= M has no horizon "
                                    "to mesh outside of: an extremal or naked Kerr), got a = " +
                                    number(a));
  require(spec.domain.empty(),
          "kerr-slice fixes its own domain (the shell r_in..r_out); set the parameters r_in and "
          "r_out instead of a domain");
  const double r_plus = kerr_outer_horizon(rs, a);
  // Unless given, r_in follows the horizon of the given rs and a (the registry's number is its
  // value at the default rs and a); the mesh records the r_in it used.
  double r_in = values.at("r_in");
  if (spec.parameters.find("r_in") == spec.parameters.end()) {
    r_in = kerr_slice_default_r_in(rs, a);
    s.parameters["r_in"] = r_in;
  }
  const double r_out = values.at("r_out");
  require(r_in > r_plus,
          "kerr-slice: r_in must be > r_+ = M + sqrt(M^2 - a^2) = " + number(r_plus) +
              " (the outer horizon, where g_rr = rho^2/Delta is infinite), got " + number(r_in));
  require(r_out > r_in,
          "kerr-slice: r_out must be > r_in (" + number(r_in) + "), got " + number(r_out));
  s.domain.kind = Domain::Kind::kShell;
  s.domain.inner_radius = r_in;
  s.domain.outer_radius = r_out;
  s.boundary_names = {"outer", "inner"};
  // The sphere r = const has equatorial circumference 2 pi sqrt((r^2 + a^2)^2 - a^2 Delta) / r,
  // close to 2 pi sqrt(r^2 + a^2); that radius sets its subdivision level (r itself at a = 0,
  // as the metric space's shell gets).
  s.spheres = {{0, r_out, std::sqrt(r_out * r_out + a * a), false},
               {1, r_in, std::sqrt(r_in * r_in + a * a), true}};
  s.metric.tensor = [rs, a](const Vec3& p) { return kerr_slice_metric(rs, a, p); };
  // r_out / 6 (63100 tets at the defaults): TetGen's refinement near the stretched inner sphere
  // cascades, and r_out / 8 gave 151542 tets, r_out / 5 135787 (its coarser outer sphere).
  if (!resolution_given(s.resolution)) s.resolution.max_edge = r_out / 6.0;
}

BuiltinSpace resolve_builtin_space(const SpaceSpec& spec) {
  const SpaceDefinition& definition = space_definition(spec.space);
  if (!definition.chart_space) throw Error("space '" + spec.space + "' is not a TetGen space");
  BuiltinSpace s;
  s.resolution = spec.resolution;
  s.parameters = resolve_parameters(spec, definition);
  s.chart = definition.info.chart;
  definition.chart_space(spec, s.parameters, s);
  const Resolution& r = s.resolution;
  // Finite as well as non-negative: an infinite bound would reach TetGen's switches as "inf".
  require(r.max_volume >= 0 && std::isfinite(r.max_volume),
          "max_volume must be a finite number >= 0, got " + number(r.max_volume));
  require(r.max_edge >= 0 && std::isfinite(r.max_edge),
          "max_edge must be a finite number >= 0, got " + number(r.max_edge));
  require(r.tolerance >= 0 && std::isfinite(r.tolerance),
          "tolerance must be a finite number >= 0, got " + number(r.tolerance));
  require(r.quality == 0 || (r.quality >= 1.0 && std::isfinite(r.quality)),
          "quality (radius-edge bound) must be 0 (off) or >= 1, got " + number(r.quality));
  // Level L has 20 * 4^L triangles: 8 is already 1.3 million, and larger levels overflow.
  require(r.sphere_subdivisions >= -1 && r.sphere_subdivisions <= 8,
          "sphere_subdivisions must be in [0, 8], got " + std::to_string(r.sphere_subdivisions));
  require(r.max_refine_passes >= 0,
          "max_refine_passes must be >= 0, got " + std::to_string(r.max_refine_passes));
  require(r.min_dihedral >= 0 && r.min_dihedral < 30,
          "min_dihedral must be in [0, 30) degrees, got " + number(r.min_dihedral));
  return s;
}

}  // namespace spacemesh
