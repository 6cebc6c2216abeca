// 2D space-meshes (issue 16): the chart domain meshed by CGAL's 2D constrained Delaunay mesher,
// lifted to R^3 and held in OpenMesh while it is assembled.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <list>
#include <map>
#include <memory>
#include <sstream>

#include "openmesh_2d.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Point2 = CDT::Point;
using Lift = std::function<Vec3(double, double)>;

// About 2 GB of CGAL triangulation; far more than a 2D picture or a fidelity study needs.
constexpr double kMaxTriangles2D = 2e7;

// CGAL's size criterion measures edges in the chart. A 2D space's resolution is an R^3 edge
// length, so this criterion lifts the three vertices and compares the lifted edges with the
// bound (the chart's stretch varies: on Flamm's paraboloid a radial chart step dr is
// sqrt(r / (r - rs)) dr long, unbounded at the horizon). The shape bound stays in the chart,
// where Delaunay refinement is guaranteed to terminate.
class LiftedSizeCriteria : public CGAL::Delaunay_mesh_criteria_2<CDT> {
 public:
  using Base = CGAL::Delaunay_mesh_criteria_2<CDT>;
  using Quality = CGAL::Delaunay_mesh_size_criteria_2<CDT>::Quality;

  LiftedSizeCriteria(double aspect_bound, double size_bound, const Lift* lift)
      : Base(aspect_bound), size_bound_(size_bound), lift_(lift) {}

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(double aspect_bound, double size_bound, const Lift* lift, const Geom_traits& geom_traits)
        : Base::Is_bad(aspect_bound, geom_traits),
          squared_size_(size_bound * size_bound),
          lift_(lift) {}

    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

    CGAL::Mesh_2::Face_badness operator()(const CDT::Face_handle& fh, Quality& q) const {
      Vec3 lifted[3];
      double chart_sq[3];
      for (int i = 0; i < 3; ++i) {
        const Point2& p = fh->vertex(i)->point();
        lifted[i] = (*lift_)(p.x(), p.y());
      }
      double max_lifted = 0;
      for (int i = 0; i < 3; ++i) {
        const Point2& a = fh->vertex((i + 1) % 3)->point();
        const Point2& b = fh->vertex((i + 2) % 3)->point();
        chart_sq[i] = CGAL::to_double(CGAL::squared_distance(a, b));
        const Vec3 d = sub(lifted[(i + 1) % 3], lifted[(i + 2) % 3]);
        max_lifted = std::max(max_lifted, dot(d, d));
      }
      q.second = max_lifted / squared_size_;
      if (q.size() > 1) {
        q.first = 1;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      std::sort(chart_sq, chart_sq + 3);
      const double area =
          2 * CGAL::to_double(CGAL::area(fh->vertex(0)->point(), fh->vertex(1)->point(),
                                         fh->vertex(2)->point()));
      q.first = area * area / (chart_sq[2] * chart_sq[1]);
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    double squared_size_;
    const Lift* lift_;
  };

  Is_bad is_bad_object() const { return Is_bad(bound(), size_bound_, lift_, traits); }

 private:
  double size_bound_;
  const Lift* lift_;
};

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A circle of the chart boundary, exact, so that boundary vertices can be put back on it after
// the mesher splits its chords.
struct Circle {
  double radius;
  int32_t boundary_id;
};

struct ChartDomain {
  double surface_area = 0;                 // in R^3, for the size estimate
  std::vector<std::vector<Point2>> loops;  // closed polygons, constrained
  std::list<Point2> hole_seeds;            // points inside holes
  std::vector<Point2> fixed_points;        // vertices the mesh must have (the cone's apex)
  std::vector<Circle> circles;             // empty for a box
  Lift lift;
  // The exact differential of the lift (unset: central differences of the lift) and the unit
  // normal (unset: the Jacobian's columns' cross product, normalised).
  std::function<std::array<Vec3, 2>(double, double)> jacobian;
  std::function<Vec3(double, double)> normal;
  std::vector<std::string> boundary_names;
};

// The Jacobian of a radial lift (x s(rho), y s(rho), w(rho)) with ds = s'(rho), dw = w'(rho).
std::array<Vec3, 2> radial_jacobian(double x, double y, double s, double ds, double dw) {
  const double rho = std::hypot(x, y);
  return {Vec3{s + x * x * ds / rho, x * y * ds / rho, dw * x / rho},
          Vec3{x * y * ds / rho, s + y * y * ds / rho, dw * y / rho}};
}

Vec3 unit_cross(const Vec3& a, const Vec3& b) {
  const Vec3 c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return scale(c, 1 / norm(c));
}

// The smooth surface at every vertex: the domain's exact Jacobian and normal, or central
// differences of the lift (step cbrt(eps) max(1, |x|), as the 3D spaces' Jacobians).
void add_differentials(const ChartDomain& domain, SpaceMesh2D& mesh) {
  const double step = std::cbrt(std::numeric_limits<double>::epsilon());
  for (const Vec2& p : mesh.chart) {
    std::array<Vec3, 2> j;
    if (domain.jacobian) {
      j = domain.jacobian(p[0], p[1]);
    } else {
      for (int d = 0; d < 2; ++d) {
        const double hd = step * std::max(1.0, std::abs(p[d]));
        Vec2 lo = p, hi = p;
        lo[d] -= hd;
        hi[d] += hd;
        j[d] = scale(sub(domain.lift(hi[0], hi[1]), domain.lift(lo[0], lo[1])), 1 / (2 * hd));
      }
    }
    Vec3 normal = domain.normal ? domain.normal(p[0], p[1]) : unit_cross(j[0], j[1]);
    // "None" is spelled one way, all NaN, in the .vtu and the 2D .bases (whose reader refuses a
    // vector that mixes numbers and NaN): a normal or a Jacobian with any entry that is not finite
    // is none, and a vertex without a normal has no Jacobian either.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto finite = [](const Vec3& v) {
      return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
    };
    if (!finite(normal)) normal = {nan, nan, nan};
    if (!finite(normal) || !finite(j[0]) || !finite(j[1]))
      j = {Vec3{nan, nan, nan}, Vec3{nan, nan, nan}};
    mesh.jacobians.push_back(j);
    mesh.normals.push_back(normal);
  }
}

std::vector<Point2> circle_polygon(double radius, double segment) {
  const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * radius / segment)));
  std::vector<Point2> loop;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    loop.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return loop;
}

double parameter(const std::map<std::string, double>& p, const std::string& name, double fallback) {
  const auto it = p.find(name);
  return it == p.end() ? fallback : it->second;
}

void refuse_unknown(const Space2DOptions& o, const std::vector<std::string>& known) {
  for (const auto& [name, value] : o.parameters) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw Error("2D space '" + o.space + "' has no parameter '" + name + "'" +
                  (list.empty() ? " (it takes none)" : " (it takes " + list + ")"));
    }
    if (!std::isfinite(value))
      throw Error("parameter " + name + " must be finite, got " + number(value));
  }
}

// A tiny max_edge would have the boundary polygons and the mesher allocate without bound; each
// domain refuses it from its R^3 area before it builds anything. An equilateral triangle of edge
// h has area sqrt(3)/4 h^2, and the mesher's average triangle is smaller (edges are at most h),
// hence the factor 2.
void refuse_oversized(double surface_area, double h) {
  const double estimate = 2 * surface_area / (std::sqrt(3.0) / 4 * h * h);
  if (estimate > kMaxTriangles2D)
    throw Error("max_edge " + number(h) + " would make about " + number(std::round(estimate)) +
                " triangles, more than the 2D mesher's limit of " + number(kMaxTriangles2D) +
                "; use a larger max_edge");
}

// The planar domains of flat and expr: "disc:R", "annulus:R0,R1" or "box:X0,Y0,X1,Y1". The
// surface area (for the size estimate) is the chart's; expr replaces it with the lifted one.
ChartDomain plane_domain(const Space2DOptions& o, double h) {
  ChartDomain d;
  d.lift = [](double x, double y) { return Vec3{x, y, 0}; };
  d.boundary_names = {"outer"};
  const std::string text = o.domain.empty() ? "disc:1" : o.domain;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  std::vector<double> values;
  if (colon != std::string::npos) {
    std::stringstream s(text.substr(colon + 1));
    for (std::string item; std::getline(s, item, ',');) {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !std::isfinite(v))
        throw Error("domain '" + text + "': '" + item + "' is not a finite number");
      values.push_back(v);
    }
  }
  if (kind == "disc" && values.size() == 1) {
    if (values[0] <= 0) throw Error("domain '" + text + "': the radius must be > 0");
    d.surface_area = M_PI * values[0] * values[0];
    refuse_oversized(d.surface_area, h);
    d.loops.push_back(circle_polygon(values[0], h));
    d.circles.push_back({values[0], 0});
    return d;
  }
  if (kind == "annulus" && values.size() == 2) {
    if (!(values[0] > 0 && values[1] > values[0]))
      throw Error("domain '" + text + "': needs 0 < R0 < R1");
    d.surface_area = M_PI * (values[1] * values[1] - values[0] * values[0]);
    refuse_oversized(d.surface_area, h);
    d.loops.push_back(circle_polygon(values[1], h));
    d.loops.push_back(circle_polygon(values[0], h));
    d.circles = {{values[1], 0}, {values[0], 1}};
    d.hole_seeds.emplace_back(0, 0);
    d.boundary_names = {"outer", "inner"};
    return d;
  }
  if (kind == "box" && values.size() == 4) {
    const double x0 = values[0], y0 = values[1], x1 = values[2], y1 = values[3];
    if (!(x1 > x0 && y1 > y0)) throw Error("domain '" + text + "': needs X0 < X1 and Y0 < Y1");
    refuse_oversized((x1 - x0) * (y1 - y0), h);
    const Point2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    std::vector<Point2> loop;
    for (int c = 0; c < 4; ++c) {
      const Point2& a = corners[c];
      const Point2& b = corners[(c + 1) % 4];
      const double length = std::sqrt(CGAL::to_double(CGAL::squared_distance(a, b)));
      const int n = std::max(1, static_cast<int>(std::ceil(length / h)));
      for (int k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) / n;
        loop.emplace_back(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()));
      }
    }
    d.loops.push_back(loop);
    d.surface_area = (x1 - x0) * (y1 - y0);
    return d;
  }
  throw Error("domain '" + text + "': a 2D " + o.space +
              " space takes disc:R, annulus:R0,R1 or box:X0,Y0,X1,Y1");
}

ChartDomain flat_domain(const Space2DOptions& o, double h) {
  refuse_unknown(o, {});
  ChartDomain d = plane_domain(o, h);
  d.jacobian = [](double, double) { return std::array<Vec3, 2>{Vec3{1, 0, 0}, Vec3{0, 1, 0}}; };
  return d;
}

// z = f(x, y): the 3D expr space's muparser embedding (w of x, y, z = 0, r), its W component the
// height. The lifted area is estimated on a 100 x 100 grid over the domain's bounding box before
// anything is meshed, which also finds a NaN or infinite f by its chart point.
ChartDomain expr_domain(const Space2DOptions& o, double h) {
  if (o.expression.empty()) throw Error("2D space 'expr' needs an expression: z = f(x, y) (w)");
  for (const auto& [name, value] : o.parameters)
    if (!std::isfinite(value))
      throw Error("parameter " + name + " must be finite, got " + number(value));
  ExpressionSpec spec;
  spec.w = o.expression;
  spec.parameters = o.parameters;
  const auto embedding = std::make_shared<Embedding>(make_expression_embedding(spec));
  const Lift height = [embedding](double x, double y) {
    const double z = embedding->map(Vec3{x, y, 0})[3];
    if (!std::isfinite(z))
      throw Error("the expression z = " + std::string("f(x, y) is ") +
                  (std::isnan(z) ? "NaN" : "infinite") + " at chart point (" + number(x) + ", " +
                  number(y) + ")");
    return Vec3{x, y, z};
  };
  // The chart domain alone first (its loops, and its size bound in the chart).
  ChartDomain d = plane_domain(o, std::numeric_limits<double>::max());
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& loop : d.loops)
    for (const Point2& p : loop) {
      x0 = std::min(x0, p.x());
      y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x());
      y1 = std::max(y1, p.y());
    }
  const bool round = !d.circles.empty();
  const double r_out = round ? d.circles[0].radius : 0;
  const double r_in = d.circles.size() > 1 ? d.circles[1].radius : 0;
  const int n = 100;
  const double dx = (x1 - x0) / n, dy = (y1 - y0) / n;
  double area = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double cx = x0 + (i + 0.5) * dx, cy = y0 + (j + 0.5) * dy;
      const double r = std::hypot(cx, cy);
      if (round && (r > r_out || r < r_in)) continue;
      const Vec3 a = height(cx - 0.5 * dx, cy - 0.5 * dy), b = height(cx + 0.5 * dx, cy - 0.5 * dy),
                 c = height(cx - 0.5 * dx, cy + 0.5 * dy);
      const Vec3 u = sub(b, a), v = sub(c, a);
      area += norm(
          Vec3{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]});
    }
  d.surface_area = std::max(area, d.surface_area);
  refuse_oversized(d.surface_area, h);
  // The loops again at the real edge size.
  ChartDomain sized = plane_domain(o, h);
  sized.surface_area = d.surface_area;
  sized.lift = height;
  return sized;
}

ChartDomain blackhole_domain(const Space2DOptions& o, double h) {
  refuse_unknown(o, {"rs", "r_in", "r_out"});
  if (!o.domain.empty()) throw Error("domain does not apply to 2D space 'blackhole' (r_in, r_out)");
  const double rs = parameter(o.parameters, "rs", 1);
  const double r_in = parameter(o.parameters, "r_in", rs);
  const double r_out = parameter(o.parameters, "r_out", 10 * rs);
  if (!(rs > 0)) throw Error("rs must be > 0, got " + number(rs));
  if (r_in < rs) throw Error("r_in must be >= rs (" + number(rs) + "), got " + number(r_in));
  if (!(r_out > r_in))
    throw Error("r_out must be > r_in (" + number(r_in) + "), got " + number(r_out));
  ChartDomain d;
  // Area of the lifted annulus, int 2 pi r sqrt(r / (r - rs)) dr, in u = sqrt(r - rs) where the
  // horizon's inverse square root cancels: int 4 pi r^(3/2) du (midpoint rule).
  const double u0 = std::sqrt(r_in - rs), u1 = std::sqrt(r_out - rs);
  const int steps = 2000;
  for (int i = 0; i < steps; ++i) {
    const double u = u0 + (u1 - u0) * (i + 0.5) / steps, r = rs + u * u;
    d.surface_area += 4 * M_PI * r * std::sqrt(r) * (u1 - u0) / steps;
  }
  refuse_oversized(d.surface_area, h);
  d.lift = [rs](double x, double y) {
    const double r = std::hypot(x, y);
    // Chart points a rounding error inside the horizon lift onto it.
    return Vec3{x, y, 2 * std::sqrt(rs * std::max(0.0, r - rs))};
  };
  // dw/dr = sqrt(rs / (r - rs)) is unbounded on the horizon (no Jacobian there), but the normal
  // (-sqrt(rs) p / r, sqrt(r - rs)) / sqrt(r) has a limit: horizontal, pointing at the axis.
  d.jacobian = [rs](double x, double y) {
    const double r = std::hypot(x, y);
    if (!(r - rs > 1e-12 * rs)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return std::array<Vec3, 2>{Vec3{nan, nan, nan}, Vec3{nan, nan, nan}};
    }
    return radial_jacobian(x, y, 1, 0, std::sqrt(rs / (r - rs)));
  };
  d.normal = [rs](double x, double y) {
    const double r = std::hypot(x, y);
    const double c = std::sqrt(rs) / r;
    return scale(Vec3{-c * x, -c * y, std::sqrt(std::max(0.0, r - rs))}, 1 / std::sqrt(r));
  };
  d.boundary_names = {"outer", "inner"};
  // At the inner circle a chart step dr is lifted to sqrt(dr^2 + dw^2), so the first ring of
  // triangles is only delta wide in the chart (delta: the step whose lifted length is h). Chords
  // longer than ~2 delta would be encroached and split by the mesher; start with them that short.
  const auto w = [rs](double r) { return 2 * std::sqrt(rs * std::max(0.0, r - rs)); };
  double lo = 0, hi = h;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::hypot(mid, w(r_in + mid) - w(r_in)) > h ? hi : lo) = mid;
  }
  d.loops.push_back(circle_polygon(r_out, h));
  d.loops.push_back(circle_polygon(r_in, std::min(h, 2 * lo)));
  d.circles = {{r_out, 0}, {r_in, 1}};
  d.hole_seeds.emplace_back(0, 0);
  return d;
}

// Both sheets of Flamm's paraboloid in the isotropic chart of the 3D wormhole: the spatial metric
// is (1 + rs / (4 rho))^4 (d rho^2 + rho^2 d phi^2), conformal to the chart, so the mesher's
// chart-shape bound gives well-shaped lifted triangles from mouth to mouth, and one annulus covers
// both sheets (the throat rho = rs / 4 is an interior circle, not a boundary).
ChartDomain wormhole_domain(const Space2DOptions& o, double h) {
  refuse_unknown(o, {"rs", "r_out"});
  if (!o.domain.empty()) throw Error("domain does not apply to 2D space 'wormhole' (r_out)");
  const double rs = parameter(o.parameters, "rs", 1);
  const double r_out = parameter(o.parameters, "r_out", 10 * rs);
  if (!(rs > 0)) throw Error("rs must be > 0, got " + number(rs));
  if (!(r_out > rs)) throw Error("r_out must be > rs (" + number(rs) + "), got " + number(r_out));
  // The mouth of sheet A: rho (1 + rs / (4 rho))^2 = r_out, the larger root; B's is its inversion.
  const double c = r_out - rs / 2;
  const double rho_a = 0.5 * (c + std::sqrt(c * c - rs * rs / 4));
  const double rho_b = rs * rs / (16 * rho_a);
  ChartDomain d;
  // Lifted area: int (1 + rs / (4 rho))^4 2 pi rho d rho, in log rho (midpoint rule).
  const int steps = 4000;
  const double t0 = std::log(rho_b), t1 = std::log(rho_a);
  for (int i = 0; i < steps; ++i) {
    const double rho = std::exp(t0 + (t1 - t0) * (i + 0.5) / steps);
    d.surface_area += std::pow(1 + rs / (4 * rho), 4) * 2 * M_PI * rho * rho * (t1 - t0) / steps;
  }
  refuse_oversized(d.surface_area, h);
  d.lift = [rs](double x, double y) {
    const double rho = std::hypot(x, y);
    const double scale = std::pow(1 + rs / (4 * rho), 2);
    const double w = 2 * std::sqrt(rs) * (std::sqrt(rho) - rs / (4 * std::sqrt(rho)));
    return Vec3{x * scale, y * scale, w};
  };
  // s = (1 + q)^2 with q = rs / (4 rho): s' = -2 (1 + q) q / rho, w' = sqrt(rs / rho) (1 + q).
  d.jacobian = [rs](double x, double y) {
    const double rho = std::hypot(x, y), q = rs / (4 * rho);
    return radial_jacobian(x, y, (1 + q) * (1 + q), -2 * (1 + q) * q / rho,
                           std::sqrt(rs / rho) * (1 + q));
  };
  d.boundary_names = {"mouth_a", "mouth_b"};
  // Both mouths are circles of areal radius r_out: the same number of chords on each.
  d.loops.push_back(circle_polygon(rho_a, h * rho_a / r_out));
  d.loops.push_back(circle_polygon(rho_b, h * rho_b / r_out));
  d.circles = {{rho_a, 0}, {rho_b, 1}};
  d.hole_seeds.emplace_back(0, 0);
  return d;
}

// The cone z = k r: flat (it unrolls to a sector of angle 2 pi / sqrt(1 + k^2)) except at the
// apex, which is a mesh vertex so that the whole angle deficit sits there, as on the smooth cone.
ChartDomain hypercone_domain(const Space2DOptions& o, double h) {
  refuse_unknown(o, {"k", "r_in", "r_out"});
  if (!o.domain.empty()) throw Error("domain does not apply to 2D space 'hypercone' (r_in, r_out)");
  const double k = parameter(o.parameters, "k", 1);
  const double r_in = parameter(o.parameters, "r_in", 0);
  const double r_out = parameter(o.parameters, "r_out", 1);
  if (!(k >= 0)) throw Error("k must be >= 0, got " + number(k));
  if (!(r_in >= 0)) throw Error("r_in must be >= 0, got " + number(r_in));
  if (!(r_out > r_in))
    throw Error("r_out must be > r_in (" + number(r_in) + "), got " + number(r_out));
  ChartDomain d;
  const double slant = std::sqrt(1 + k * k);
  d.surface_area = M_PI * (r_out * r_out - r_in * r_in) * slant;
  refuse_oversized(d.surface_area, h);
  d.lift = [k](double x, double y) { return Vec3{x, y, k * std::hypot(x, y)}; };
  // No Jacobian and no normal at the apex (NaN from 0 / 0): the triangles round it walk flat.
  d.jacobian = [k](double x, double y) { return radial_jacobian(x, y, 1, 0, k); };
  // A radial chart step dr is sqrt(1 + k^2) dr long; circles are not stretched.
  d.loops.push_back(circle_polygon(r_out, h));
  d.circles.push_back({r_out, 0});
  if (r_in > 0) {
    d.boundary_names = {"outer", "inner"};
    d.loops.push_back(circle_polygon(r_in, h));
    d.circles.push_back({r_in, 1});
    d.hole_seeds.emplace_back(0, 0);
  } else {
    d.boundary_names = {"outer"};
    d.fixed_points.emplace_back(0, 0);
  }
  return d;
}

// The torus of revolution. CGAL's 2D mesher has no periodic mode (it would split the seam's
// chords differently on the two sides), so the periodic chart is a structured grid: n_u by n_v
// vertices, each chart quad cut along alternating diagonals (no preferred direction), with the
// last row and column glued to the first by sharing their vertices. The rows sit at half steps
// v = (j + 1/2) dv, so that the outer (v = 0) and inner (v = pi) equators run through triangles,
// not along edges.
SpaceMesh2D torus_mesh(const Space2DOptions& o, double h) {
  refuse_unknown(o, {"R", "a"});
  if (!o.domain.empty()) throw Error("domain does not apply to 2D space 'torus' (R, a)");
  const double big = parameter(o.parameters, "R", 3);
  const double a = parameter(o.parameters, "a", 1);
  if (!(a > 0)) throw Error("a must be > 0, got " + number(a));
  if (!(big > a)) throw Error("R must be > a (" + number(a) + "), got " + number(big));
  refuse_oversized(4 * M_PI * M_PI * big * a, h);
  // The diagonals are at most sqrt(2) times the longer of a quad's sides.
  const int nu = std::max(3, static_cast<int>(std::ceil(2 * M_PI * (big + a) * std::sqrt(2) / h)));
  const int nv = std::max(3, static_cast<int>(std::ceil(2 * M_PI * a * std::sqrt(2) / h)));
  SpaceMesh2D mesh;
  mesh.space = "torus";
  mesh.max_edge = h;
  mesh.parameters = {{"R", big}, {"a", a}};
  mesh.period = {2 * M_PI, 2 * M_PI};
  const auto id = [nu, nv](int i, int j) { return ((j % nv) * nu) + (i % nu); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * (j + 0.5) / nv;
      mesh.chart.push_back({u, v});
      mesh.embedding.push_back({(big + a * std::cos(v)) * std::cos(u),
                                (big + a * std::cos(v)) * std::sin(u), a * std::sin(v)});
      mesh.jacobians.push_back(
          {Vec3{-(big + a * std::cos(v)) * std::sin(u), (big + a * std::cos(v)) * std::cos(u), 0},
           Vec3{-a * std::sin(v) * std::cos(u), -a * std::sin(v) * std::sin(u), a * std::cos(v)}});
      mesh.normals.push_back({std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)});
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int32_t p00 = id(i, j), p10 = id(i + 1, j), p11 = id(i + 1, j + 1), p01 = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        mesh.triangles.push_back({p00, p10, p11});
        mesh.triangles.push_back({p00, p11, p01});
      } else {
        mesh.triangles.push_back({p00, p10, p01});
        mesh.triangles.push_back({p10, p11, p01});
      }
    }
  mesh.edge_boundary.assign(mesh.triangles.size(), {-1, -1, -1});
  return mesh;
}

double twice_chart_area(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace

std::vector<std::string> space_2d_names() {
  return {"flat", "blackhole", "wormhole", "hypercone", "torus", "expr"};
}

SpaceMesh2D generate_space_2d(const Space2DOptions& o) {
  const std::vector<std::string> names = space_2d_names();
  if (std::find(names.begin(), names.end(), o.space) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error("unknown 2D space '" + o.space + "' (2D spaces: " + list +
                (o.space == "surface" ? "; an imported surface is surface_space_2d's"
                                      : ", and surface, an imported file: --surface FILE") +
                ")");
  }
  if (o.max_edge < 0 || !std::isfinite(o.max_edge))
    throw Error("max_edge must be a finite number > 0, got " + number(o.max_edge));
  const double rs = parameter(o.parameters, "rs", 1);
  // Default resolutions: 1/8 of the disc's radius (flat, hypercone), rs / 2 (blackhole,
  // wormhole), a / 4 (torus).
  double h = o.max_edge;
  if (!(h > 0)) {
    if (o.space == "flat" || o.space == "expr") h = 0.125;
    if (o.space == "blackhole" || o.space == "wormhole") h = 0.5 * rs;
    if (o.space == "hypercone") h = 0.125 * parameter(o.parameters, "r_out", 1);
    if (o.space == "torus") h = 0.25 * parameter(o.parameters, "a", 1);
  }
  if (o.space == "torus") {
    SpaceMesh2D torus = torus_mesh(o, h);
    detail::OpenMesh2D held;
    detail::build_openmesh_2d(torus, held);
    if (held.refused_triangle >= 0)
      throw Error("2D meshing failed: OpenMesh refused triangle " +
                  std::to_string(held.refused_triangle) + " of the torus (non-manifold)");
    return torus;
  }
  if (o.space != "expr" && !o.expression.empty())
    throw Error("an expression applies to 2D space 'expr' only, not '" + o.space + "'");
  const ChartDomain domain = o.space == "expr"        ? expr_domain(o, h)
                             : o.space == "flat"      ? flat_domain(o, h)
                             : o.space == "blackhole" ? blackhole_domain(o, h)
                             : o.space == "wormhole"  ? wormhole_domain(o, h)
                                                      : hypercone_domain(o, h);

  CDT cdt;
  for (const auto& loop : domain.loops) {
    std::vector<CDT::Vertex_handle> v;
    for (const Point2& p : loop) v.push_back(cdt.insert(p));
    for (size_t k = 0; k < v.size(); ++k) cdt.insert_constraint(v[k], v[(k + 1) % v.size()]);
  }
  for (const Point2& p : domain.fixed_points) cdt.insert(p);
  LiftedSizeCriteria criteria(0.125, h, &domain.lift);
  CGAL::refine_Delaunay_mesh_2(cdt, domain.hole_seeds.begin(), domain.hole_seeds.end(), criteria,
                               false);

  // The mesher splits constrained chords at their midpoints; those vertices go back onto the
  // exact circle (they moved by at most chord^2 / (8 r), far below the adjacent triangles'
  // heights, and the orientation check below would catch an inversion).
  std::map<CDT::Vertex_handle, int32_t> index;
  SpaceMesh2D mesh;
  mesh.space = o.space;
  mesh.max_edge = h;
  mesh.boundary_names = domain.boundary_names;
  for (const auto& [name, value] : o.parameters) mesh.parameters[name] = value;
  if (o.space == "blackhole") {
    mesh.parameters["rs"] = rs;
    mesh.parameters["r_in"] = domain.circles[1].radius;
    mesh.parameters["r_out"] = domain.circles[0].radius;
  }
  if (o.space == "wormhole") {
    mesh.parameters["rs"] = rs;
    mesh.parameters["r_out"] = parameter(o.parameters, "r_out", 10 * rs);
  }
  if (o.space == "hypercone") {
    mesh.parameters["k"] = parameter(o.parameters, "k", 1);
    mesh.parameters["r_in"] = parameter(o.parameters, "r_in", 0);
    mesh.parameters["r_out"] = domain.circles[0].radius;
  }
  const auto vertex_index = [&](CDT::Vertex_handle v) {
    const auto [it, inserted] = index.emplace(v, static_cast<int32_t>(mesh.chart.size()));
    if (inserted) mesh.chart.push_back({v->point().x(), v->point().y()});
    return it->second;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<int32_t, 3> tri{};
    std::array<int32_t, 3> boundary{-1, -1, -1};
    for (int e = 0; e < 3; ++e) tri[e] = vertex_index(f->vertex(e));
    for (int e = 0; e < 3; ++e) {
      // Our edge e (vertex e to e + 1) is CGAL's edge opposite vertex e + 2.
      const int cgal_edge = (e + 2) % 3;
      const auto n = f->neighbor(cgal_edge);
      if (!cdt.is_infinite(n) && n->is_in_domain()) continue;
      boundary[e] = 0;
      if (domain.circles.size() > 1) {
        const Point2& a = f->vertex(e)->point();
        const Point2& b = f->vertex((e + 1) % 3)->point();
        const double r = std::hypot(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()));
        const Circle* nearest = &domain.circles[0];
        for (const Circle& c : domain.circles)
          if (std::abs(r - c.radius) < std::abs(r - nearest->radius)) nearest = &c;
        boundary[e] = nearest->boundary_id;
      }
    }
    mesh.triangles.push_back(tri);
    mesh.edge_boundary.push_back(boundary);
  }
  if (mesh.triangles.empty()) throw Error("the 2D mesher produced no triangles");
  if (!domain.circles.empty()) {
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int e = 0; e < 3; ++e) {
        const int32_t id = mesh.edge_boundary[t][e];
        if (id < 0) continue;
        const Circle& c = *std::find_if(domain.circles.begin(), domain.circles.end(),
                                        [id](const Circle& k) { return k.boundary_id == id; });
        for (int32_t v : {mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3]}) {
          Vec2& p = mesh.chart[v];
          const double r = std::hypot(p[0], p[1]);
          p = {p[0] * c.radius / r, p[1] * c.radius / r};
        }
      }
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (!(twice_chart_area(mesh.chart[tri[0]], mesh.chart[tri[1]], mesh.chart[tri[2]]) > 0))
      throw Error("2D meshing failed: triangle " + std::to_string(t) +
                  " is not positively oriented after putting the boundary on its circles (try "
                  "a smaller max_edge)");
  }
  mesh.embedding.reserve(mesh.chart.size());
  for (const Vec2& p : mesh.chart) mesh.embedding.push_back(domain.lift(p[0], p[1]));
  add_differentials(domain, mesh);

  // Assembled once in OpenMesh: it refuses a non-manifold result outright, which the mesher
  // should never produce; the checks then run on the plain arrays.
  detail::OpenMesh2D held;
  detail::build_openmesh_2d(mesh, held);
  if (held.refused_triangle >= 0)
    throw Error("2D meshing failed: OpenMesh refused triangle " +
                std::to_string(held.refused_triangle) + " (non-manifold)");
  return mesh;
}

}  // namespace spacemesh
