// The closed-form fidelity rows (closed_forms.h): each space's rays are walked by the CPU
// reference in double, on each mesh with flat geodesics and with the interpolated connection (the
// intrinsic smooth model, from the space's metric), and compared with a formula: the hyperbolic
// distance, the great circle of S^3, the straight line modulo the lattice, the Ellis drainhole's
// swept angle (elliptic integrals).
#include "spacemesh/bench/closed_forms.h"

#include <algorithm>
#include <array>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/ellint_1.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "bench_internal.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Vec4d = std::array<double, 4>;

// cosh d = 1 + 2 |p - q|^2 / ((1 - |p|^2)(1 - |q|^2)) in the unit Poincare ball.
double poincare_distance(const Vec3& p, const Vec3& q) {
  const double pq = norm(sub(p, q)), pp = norm(p), qq = norm(q);
  return std::acosh(1 + 2 * pq * pq / ((1 - pp * pp) * (1 - qq * qq)));
}

// Inverse stereographic projection onto the unit S^3 (chart origin -> (0, 0, 0, 1)), its unit
// tangent along a chart vector, and the projection back from (0, 0, 0, -1).
Vec4d to_sphere(const Vec3& p) {
  const double s = 1 + dot(p, p);
  return {2 * p[0] / s, 2 * p[1] / s, 2 * p[2] / s, 2 / s - 1};
}
Vec4d unit_tangent(const Vec3& p, const Vec3& d) {
  const double s = 1 + dot(p, p), pd = dot(p, d);
  Vec4d t{};
  for (int c = 0; c < 3; ++c) t[c] = 2 * d[c] / s - 4 * p[c] * pd / (s * s);
  t[3] = -4 * pd / (s * s);
  const double n = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3]);
  for (double& c : t) c /= n;
  return t;
}
Vec3 to_chart(const Vec4d& y) {
  return {y[0] / (1 + y[3]), y[1] / (1 + y[3]), y[2] / (1 + y[3])};
}
Vec3 great_circle_point(const Vec3& p, const Vec3& d, double L) {
  const Vec4d P = to_sphere(p), V = unit_tangent(p, d);
  Vec4d y{};
  for (int c = 0; c < 4; ++c) y[c] = std::cos(L) * P[c] + std::sin(L) * V[c];
  return to_chart(y);
}
double sphere_distance(const Vec3& p, const Vec3& q) {
  const Vec4d P = to_sphere(p), Q = to_sphere(q);
  double d = 0;
  for (int c = 0; c < 4; ++c) d += P[c] * Q[c];
  return std::acos(std::max(-1.0, std::min(1.0, d)));
}

// The distance in the unit 3-torus between two points of its fundamental domain.
double torus_distance(const Vec3& a, const Vec3& b) {
  double sum = 0;
  for (int c = 0; c < 3; ++c) {
    double d = a[c] - b[c];
    d -= std::round(d);
    sum += d * d;
  }
  return std::sqrt(sum);
}

// Every mesh is walked by both, flat first, so that each connection row follows the flat row of
// the same mesh and rays.
constexpr GeodesicModel kModels[2] = {GeodesicModel::kFlat, GeodesicModel::kConnection};

struct RayCase {
  Vec3 from, dir;
  double max_length = 0;  // 0: to the boundary
};

// What a walked ray is compared with: writes the end-point error and the length error (either
// negative: not measured) of a hit that ended at chart point `end`.
using Compare = std::function<void(const RayCase&, const RayHit&, const Vec3& end,
                                   double& end_error, double& length_error)>;

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// A generated, checked and packed mesh, and what a row says of it.
struct Meshed {
  SpaceSpec spec;
  size_t tets = 0;
  PackedMesh mesh;
};

Meshed generate_checked(const SpaceSpec& spec) {
  GenerateOptions options;
  options.quiet = true;
  GenerateResult generated = generate_space(spec, options);
  if (!generated.checks.passed())
    throw Error("closed forms: the " + spec.space +
                " mesh fails its checks: " + generated.checks.summary());
  return {spec, generated.mesh.tets.size(), pack_bases(generated.mesh)};
}

// `expected_boundary` >= 0: a ray that ends on another boundary has failed too.
ClosedFormRow measure_on(const Meshed& meshed, GeodesicModel geodesics,
                         const std::vector<RayCase>& cases, RayStatus expected,
                         const Compare& compare, int32_t expected_boundary = -1) {
  ClosedFormRow row;
  row.space = meshed.spec.space;
  row.geodesics = geodesic_model_name(geodesics);
  row.max_edge = meshed.spec.resolution.max_edge;
  row.tets = meshed.tets;
  const PackedMesh& mesh = meshed.mesh;
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 0, geodesics);
  std::vector<RayStart> starts;
  std::vector<size_t> which;
  for (size_t i = 0; i < cases.size(); ++i) {
    auto ray = chart_ray(mesh, locator, cases[i].from, cases[i].dir);
    if (!ray) {
      ++row.failed;
      continue;
    }
    ray->max_length = cases[i].max_length;
    starts.push_back(*ray);
    which.push_back(i);
  }
  const std::vector<RayHit> hits = walker->walk(starts, 1000000);
  std::vector<double> ends, lengths;
  for (size_t k = 0; k < hits.size(); ++k) {
    if (hits[k].status != expected ||
        (expected_boundary >= 0 && hits[k].boundary_id != expected_boundary)) {
      ++row.failed;
      continue;
    }
    double end_error = -1, length_error = -1;
    compare(cases[which[k]], hits[k], chart_point(mesh, hits[k].base, hits[k].position), end_error,
            length_error);
    if (end_error >= 0) ends.push_back(end_error);
    if (length_error >= 0) lengths.push_back(length_error);
  }
  row.rays = hits.size();
  if (!ends.empty()) {
    row.end_worst = *std::max_element(ends.begin(), ends.end());
    row.end_median = median(ends);
  }
  if (!lengths.empty()) {
    row.length_worst = *std::max_element(lengths.begin(), lengths.end());
    row.length_median = median(lengths);
  }
  return row;
}

std::vector<Vec3> gaussian_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> dirs;
  for (int i = 0; i < n; ++i) dirs.push_back({gauss(rng), gauss(rng), gauss(rng)});
  return dirs;
}

// Observed order of the worst error against the nearest earlier row of the same space, rays and
// geodesics (the rows of one mesh's two models sit between).
void fill_orders(std::vector<ClosedFormRow>& rows) {
  for (size_t i = 1; i < rows.size(); ++i) {
    const ClosedFormRow& b = rows[i];
    size_t j = i;
    while (j > 0 && (rows[j - 1].space != b.space || rows[j - 1].rays_kind != b.rays_kind ||
                     rows[j - 1].geodesics != b.geodesics))
      --j;
    if (j == 0) continue;
    const ClosedFormRow& a = rows[j - 1];
    const double ea = a.end_worst >= 0 ? a.end_worst : a.length_worst;
    const double eb = b.end_worst >= 0 ? b.end_worst : b.length_worst;
    if (ea > 1e-9 && eb > 1e-9 && a.max_edge != b.max_edge)
      rows[i].order = std::log(ea / eb) / std::log(a.max_edge / b.max_edge);
  }
}

std::string fmt(double v, const char* format = "%.3g") {
  if (v < 0) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

// An order may be negative (the error grew with refinement), which fmt would print as n/a.
std::string order_text(double order) {
  if (order == 0) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", order);
  return text;
}

}  // namespace

EllisGeodesic ellis_geodesic(double b, double l_max, double L, double l0) {
  if (!(b > 0) || !(l_max > 0) || !(L >= 0) || !(std::abs(l0) < l_max))
    throw Error("ellis_geodesic: needs b > 0, l_max > 0, L >= 0 and |l0| < l_max");
  if (L == b)
    throw Error("ellis_geodesic: L = b is the throat's circular orbit; it reaches no mouth");
  const auto r = [b](double l) { return std::sqrt(l * l + b * b); };
  if (r(l0) < L)
    throw Error("ellis_geodesic: no geodesic of angular momentum L starts at l0 (r(l0) < L)");
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  const auto integrate = [](const auto& f, double from, double to) {
    return from == to ? 0.0 : GK::integrate(f, from, to, 20, 1e-14);
  };
  EllisGeodesic g;
  if (L == 0) {  // radial: through the throat at constant angles, length l0 + l_max
    g.length = l0 + l_max;
    return g;
  }
  if (L < b) {
    const double k = L / b, K = boost::math::ellint_1(k);
    // The sweep from the throat to l (odd in l): r = b / sin t turns it into k dt / sqrt(1 -
    // k^2 sin^2 t) over [asin(b / r(l)), pi / 2].
    const auto G = [&](double l) {
      const double sweep = k * (K - boost::math::ellint_1(k, std::asin(b / r(l))));
      return l < 0 ? -sweep : sweep;
    };
    g.phi = G(l0) + G(l_max);
    g.length =
        integrate([&](double l) { return r(l) / std::sqrt(r(l) * r(l) - L * L); }, -l_max, l0);
    return g;
  }
  // L > b: r = L / sin t turns the sweep from the turning point r = L out to r into
  // dt / sqrt(1 - q^2 sin^2 t) over [asin(L / r), pi / 2]. The length in u = sqrt(r^2 - L^2)
  // (l dl = u du): ds = sqrt(u^2 + L^2) / sqrt(u^2 + L^2 - b^2) du, smooth at u = 0.
  const double q = b / L, K = boost::math::ellint_1(q);
  const auto H = [&](double l) { return K - boost::math::ellint_1(q, std::asin(L / r(l))); };
  const auto u = [&](double l) { return std::sqrt(std::max(0.0, r(l) * r(l) - L * L)); };
  const auto ds = [&](double v) {
    return std::sqrt(v * v + L * L) / std::sqrt(v * v + L * L - b * b);
  };
  g.through = l0 <= 0;
  if (l0 > 0) {  // in to the turning point, back out by l = +l_max
    g.phi = H(l0) + H(l_max);
    g.length = integrate(ds, 0, u(l0)) + integrate(ds, 0, u(l_max));
  } else {  // on sheet B moving away from the throat, out by l = -l_max
    g.phi = H(l_max) - H(l0);
    g.length = integrate(ds, u(l0), u(l_max));
  }
  return g;
}

ClosedFormTable run_closed_form_study(const ClosedFormOptions& options) {
  ClosedFormTable table;
  table.machine = machine_description();
  const auto progress = [&](const ClosedFormRow& row) {
    if (options.progress)
      options.progress(row.space + " " + row.setting + ", " + row.geodesics + ", max_edge " +
                       fmt(row.max_edge) + ": " + std::to_string(row.tets) + " tets, worst end " +
                       fmt(row.end_worst) + ", worst length " + fmt(row.length_worst));
  };

  // Hyperbolic: 40 rays to the boundary; the length against the distance of the ends.
  {
    std::vector<RayCase> cases;
    for (const Vec3& d : gaussian_directions(40, 5)) cases.push_back({{0.15, -0.1, 0.05}, d, 0});
    const std::vector<double> edges =
        options.quick ? std::vector<double>{1.0} : std::vector<double>{1.0, 0.7, 0.5};
    for (double h : edges) {
      SpaceSpec spec;
      spec.space = "hyperbolic";
      spec.parameters["rho"] = 1.5;
      spec.resolution.max_edge = h;
      const Meshed meshed = generate_checked(spec);
      for (GeodesicModel model : kModels) {
        ClosedFormRow row = measure_on(meshed, model, cases, RayStatus::kBoundary,
                                       [](const RayCase& c, const RayHit& hit, const Vec3& end,
                                          double&, double& length_error) {
                                         length_error =
                                             std::abs(hit.length - poincare_distance(c.from, end));
                                       });
        row.setting = "R 1, rho 1.5";
        row.rays_kind = "40 to the boundary from (0.15, -0.1, 0.05)";
        progress(row);
        table.rows.push_back(row);
      }
    }
  }

  // Spherical: rays of length 1.2 (end point and distance), and whole great circles (2 pi).
  {
    // Not 0.5 or 0.4: TetGen's quality refinement of the stretched chart cascades there (29950
    // and 45071 tets, more than 0.3 gives).
    const std::vector<double> edges =
        options.quick ? std::vector<double>{0.6} : std::vector<double>{0.6, 0.3};
    std::vector<RayCase> arcs;
    for (const Vec3& d : gaussian_directions(24, 11)) arcs.push_back({{0.2, -0.1, 0.15}, d, 1.2});
    // Great circles through the chart's unit sphere (the centre's equator): a point on it and a
    // tangent direction, from seeded Gaussians.
    std::vector<RayCase> circles;
    {
      const std::vector<Vec3> g = gaussian_directions(24, 13);
      for (size_t i = 0; i + 1 < g.size(); i += 2) {
        const Vec3 p = normalized(g[i]);
        const Vec3 t = normalized(sub(g[i + 1], scale(p, dot(g[i + 1], p))));
        circles.push_back({p, t, 2 * kPi});
      }
    }
    std::vector<Meshed> meshes;
    for (double h : edges) {
      SpaceSpec spec;
      spec.space = "spherical";
      spec.parameters["rho"] = 2.0;
      spec.resolution.max_edge = h;
      meshes.push_back(generate_checked(spec));
    }
    for (int kind = 0; kind < 2; ++kind)
      for (const Meshed& meshed : meshes)
        for (GeodesicModel model : kModels) {
          ClosedFormRow row = measure_on(
              meshed, model, kind == 0 ? arcs : circles, RayStatus::kLength,
              [kind](const RayCase& c, const RayHit&, const Vec3& end, double& end_error,
                     double& length_error) {
                end_error = sphere_distance(end, great_circle_point(c.from, c.dir, c.max_length));
                if (kind == 0) length_error = std::abs(c.max_length - sphere_distance(c.from, end));
              });
          row.setting = "R 1, rho 2";
          row.rays_kind = kind == 0
                              ? "24 arcs of length 1.2 from (0.2, -0.1, 0.15)"
                              : "12 great circles of length 2 pi through the chart's unit sphere";
          progress(row);
          table.rows.push_back(row);
        }
  }

  // The flat 3-torus: rays of length 2.5 against p + L d modulo the lattice.
  {
    std::vector<RayCase> cases;
    for (const Vec3& d : gaussian_directions(40, 17))
      cases.push_back({{0.3, 0.4, 0.45}, normalized(d), 2.5});
    const std::vector<double> edges =
        options.quick ? std::vector<double>{0.5} : std::vector<double>{0.5, 0.25};
    for (double h : edges) {
      SpaceSpec spec;
      spec.space = "flat";
      spec.domain = "box:0,0,0,1,1,1";
      spec.periodic = "xyz";
      spec.resolution.max_edge = h;
      const Meshed meshed = generate_checked(spec);
      for (GeodesicModel model : kModels) {
        ClosedFormRow row = measure_on(
            meshed, model, cases, RayStatus::kLength,
            [](const RayCase& c, const RayHit&, const Vec3& end, double& end_error, double&) {
              end_error = torus_distance(end, add(c.from, scale(c.dir, c.max_length)));
            });
        row.space = "torus3";
        row.setting = "unit box, xyz glued";
        row.rays_kind = "40 of length 2.5 from (0.3, 0.4, 0.45), against p + L d mod the lattice";
        progress(row);
        table.rows.push_back(row);
      }
    }
  }
  // The Ellis drainhole (b 1, l_max 6; the rays of tests/tracer/ellis_space_test.cpp): radial rays
  // through the throat, and rays of angular momentum L = 0.5 b (through the throat) and 1.5 b
  // (turned back), against ellis_geodesic. A geodesic stays in the chart plane through the
  // centre that holds its start and direction (spherical symmetry), so the exit point is the
  // start's chart direction e1 turned by the swept angle toward the direction's tangential part
  // e2; a radial one leaves at the start's own angles, on the other sheet.
  {
    constexpr double b = 1, l_max = 6;
    constexpr int32_t kMouthA = 0, kMouthB = 1;  // l = +l_max (sheet A), l = -l_max (sheet B)
    const double mouth_radius = std::sqrt(l_max * l_max + b * b);  // both mouths' areal radius
    const auto chart_radius = [&](double l) { return l + std::sqrt(l * l + b * b); };
    const std::vector<double> edges =
        options.quick ? std::vector<double>{3.0} : std::vector<double>{3.0, 1.5};
    std::vector<Meshed> meshes;
    for (double h : edges) {
      SpaceSpec spec;
      spec.space = "ellis";
      spec.parameters["b"] = b;
      spec.parameters["l_max"] = l_max;
      spec.resolution.max_edge = h;
      meshes.push_back(generate_checked(spec));
    }
    struct Kind {
      double L, l0;
      int rays;
      unsigned seed;
      const char* text;
    };
    // The radial rays start at l = l_max - 1, inside the coarse mesh's polyhedral mouth.
    const Kind kinds[3] = {
        {0, l_max - 1, 16, 5, "16 radial from l = 5: length 11, exit at the start's angles"},
        {0.5, 3, 6, 17, "6 with L = 0.5 b from l = 3: through the throat, phi 1.4415"},
        {1.5, 3, 6, 17, "6 with L = 1.5 b from l = 3: turned back, phi 2.8659"}};
    for (const Kind& kind : kinds) {
      const EllisGeodesic expected = ellis_geodesic(b, l_max, kind.L, kind.l0);
      // The chart is conformal: the chart angle from the inward radial is the metric angle, and
      // L = r sin(alpha).
      const double alpha = std::asin(kind.L / std::sqrt(kind.l0 * kind.l0 + b * b));
      const std::vector<Vec3> normals = gaussian_directions(kind.rays, kind.seed);
      const std::vector<Vec3> others = gaussian_directions(kind.rays, kind.seed + 6);
      std::vector<RayCase> cases;
      for (int i = 0; i < kind.rays; ++i) {
        const Vec3 e1 = normalized(normals[i]);
        const Vec3 e2 = normalized(sub(others[i], scale(e1, dot(others[i], e1))));
        cases.push_back({scale(e1, chart_radius(kind.l0)),
                         add(scale(e1, -std::cos(alpha)), scale(e2, std::sin(alpha))), 0});
      }
      for (const Meshed& meshed : meshes)
        for (GeodesicModel model : kModels) {
          ClosedFormRow row = measure_on(
              meshed, model, cases, RayStatus::kBoundary,
              [&](const RayCase& c, const RayHit& hit, const Vec3& end, double& end_error,
                  double& length_error) {
                const Vec3 e1 = normalized(c.from);
                Vec3 exit = e1;
                if (kind.L > 0) {
                  const Vec3 e2 = normalized(sub(c.dir, scale(e1, dot(c.dir, e1))));
                  exit = add(scale(e1, std::cos(expected.phi)), scale(e2, std::sin(expected.phi)));
                }
                const double cosine = std::max(-1.0, std::min(1.0, dot(normalized(end), exit)));
                end_error = mouth_radius * std::acos(cosine);  // on the mouth's sphere
                length_error = std::abs(hit.length - expected.length);
              },
              expected.through ? kMouthB : kMouthA);
          row.setting = "b 1, l_max 6";
          row.rays_kind = kind.text;
          progress(row);
          table.rows.push_back(row);
        }
    }
  }
  fill_orders(table.rows);
  return table;
}

std::string closed_form_markdown(const ClosedFormTable& table) {
  std::ostringstream md;
  md << "Machine: " << table.machine
     << ". CPU reference walker, double; each mesh walked with flat geodesics and with the "
        "interpolated connection (`--geodesics connection`); errors in units of R (the unit box "
        "for the torus, b for ellis).\n\n";
  md << "| space | setting | rays | geodesics | max_edge | tets | worst end error | median end "
        "error | worst "
        "\\|L − d\\| | median \\|L − d\\| | order | failed |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ClosedFormRow& r : table.rows)
    md << "| " << r.space << " | " << r.setting << " | " << r.rays_kind << " | " << r.geodesics
       << " | " << fmt(r.max_edge) << " | " << r.tets << " | " << fmt(r.end_worst) << " | "
       << fmt(r.end_median) << " | " << fmt(r.length_worst) << " | " << fmt(r.length_median)
       << " | " << order_text(r.order) << " | " << r.failed << " |\n";
  return md.str();
}

std::string closed_form_json(const ClosedFormTable& table) {
  nlohmann::json j;
  j["machine"] = table.machine;
  j["rows"] = nlohmann::json::array();
  const auto value = [](double v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  for (const ClosedFormRow& r : table.rows)
    j["rows"].push_back({{"space", r.space},
                         {"setting", r.setting},
                         {"rays_kind", r.rays_kind},
                         {"geodesics", r.geodesics},
                         {"max_edge", r.max_edge},
                         {"tets", r.tets},
                         {"rays", r.rays},
                         {"failed", r.failed},
                         {"end_worst", value(r.end_worst)},
                         {"end_median", value(r.end_median)},
                         {"length_worst", value(r.length_worst)},
                         {"length_median", value(r.length_median)},
                         {"order", r.order}});
  return j.dump(2) + "\n";
}

}  // namespace spacemesh::bench
