// `spacetrace bench closed-forms` on its quick series (one mesh per space): every ray starts and
// ends as it should, the flat 3-torus walks its straight lines to rounding, the curved spaces are
// within their documented coarse-mesh errors, the connection model's rows are well inside the
// flat walk's on the same meshes, and the table and JSON name every row.
#include "spacemesh/bench/closed_forms.h"

#include <gtest/gtest.h>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include "spacemesh/util/error.h"

namespace spacemesh::test {
namespace {

TEST(ClosedForms, QuickStudyMeetsTheClosedForms) {
  bench::ClosedFormOptions options;
  options.quick = true;
  const bench::ClosedFormTable table = bench::run_closed_form_study(options);
  // hyperbolic, spherical arcs, great circles, torus, ellis radial, L = 0.5 b, L = 1.5 b: each
  // walked flat, then by the connection, on the same mesh with the same rays.
  ASSERT_EQ(table.rows.size(), 14u);
  for (size_t i = 0; i < table.rows.size(); ++i) {
    const bench::ClosedFormRow& row = table.rows[i];
    EXPECT_EQ(row.failed, 0u) << row.space << " " << row.geodesics << " " << row.rays_kind;
    EXPECT_GT(row.rays, 0u);
    EXPECT_EQ(row.geodesics, i % 2 == 0 ? "flat" : "connection") << i;
    if (i % 2 == 1) {
      EXPECT_EQ(row.rays_kind, table.rows[i - 1].rays_kind) << i;
      EXPECT_EQ(row.tets, table.rows[i - 1].tets) << i;
    }
  }
  const bench::ClosedFormRow &hyperbolic = table.rows[0], &hyperbolic_c = table.rows[1],
                             &arcs = table.rows[2], &arcs_c = table.rows[3],
                             &circles = table.rows[4], &circles_c = table.rows[5],
                             &torus = table.rows[6], &torus_c = table.rows[7];
  EXPECT_EQ(hyperbolic.space, "hyperbolic");
  EXPECT_LT(hyperbolic.length_worst, 0.15);  // 0.117 at max_edge 1 (docs/fidelity.md)
  EXPECT_GT(hyperbolic.length_worst, 0);     // a coarse mesh is not exact
  // The connection: 0.0151 (7.7x better; the polyhedral boundary where the rays end is in both).
  EXPECT_LT(hyperbolic_c.length_worst, 0.02);
  EXPECT_LT(hyperbolic_c.length_worst, hyperbolic.length_worst / 4);
  EXPECT_GT(hyperbolic_c.length_worst, 0);
  EXPECT_EQ(arcs.space, "spherical");
  EXPECT_LT(arcs.end_worst, 0.25);  // 0.186 at max_edge 0.6
  EXPECT_LT(arcs.length_worst, 0.04);
  EXPECT_LT(circles.end_worst, 0.5);  // 0.374
  EXPECT_EQ(circles.length_worst, -1);
  // The connection: arcs 0.000682 in end point (270x better), circles 0.00588 (64x).
  EXPECT_LT(arcs_c.end_worst, 0.001);
  EXPECT_LT(arcs_c.end_worst, arcs.end_worst / 50);
  EXPECT_LT(arcs_c.length_worst, arcs.length_worst / 10);
  EXPECT_LT(circles_c.end_worst, 0.008);
  EXPECT_LT(circles_c.end_worst, circles.end_worst / 20);
  EXPECT_EQ(torus.space, "torus3");
  EXPECT_LT(torus.end_worst, 1e-9);
  EXPECT_LT(torus_c.end_worst, 1e-9);  // the flat metric's Christoffel symbols are zero
  // The Ellis drainhole at max_edge 3 (docs/fidelity.md): every ray leaves by the right mouth
  // (failed counts the others) within its coarse-mesh error on the mouth sphere and in length;
  // the connection's end errors are 5-40x smaller than the flat walk's.
  const double end_bound[3] = {6.5, 4.5, 2.0};              // measured 5.37, 3.76, 1.58
  const double length_bound[3] = {0.55, 0.6, 0.4};          // measured 0.452, 0.493, 0.304
  const double connection_end_bound[3] = {0.4, 0.15, 0.3};  // measured 0.287, 0.0919, 0.199
  for (size_t i = 0; i < 3; ++i) {
    const bench::ClosedFormRow &row = table.rows[8 + 2 * i], &row_c = table.rows[9 + 2 * i];
    EXPECT_EQ(row.space, "ellis");
    EXPECT_GT(row.end_worst, 0);
    EXPECT_LT(row.end_worst, end_bound[i]) << row.rays_kind;
    EXPECT_LT(row.length_worst, length_bound[i]) << row.rays_kind;
    EXPECT_EQ(row_c.space, "ellis");
    EXPECT_LT(row_c.end_worst, connection_end_bound[i]) << row_c.rays_kind;
    EXPECT_LT(row_c.end_worst, row.end_worst / 5) << row_c.rays_kind;
    EXPECT_LT(row_c.length_worst, row.length_worst) << row_c.rays_kind;
  }
  const std::string md = bench::closed_form_markdown(table);
  for (const char* name : {"| hyperbolic |", "| spherical |", "| torus3 |", "| ellis |", "| flat |",
                           "| connection |", "| geodesics |"})
    EXPECT_NE(md.find(name), std::string::npos) << name;
  const nlohmann::json j = nlohmann::json::parse(bench::closed_form_json(table));
  EXPECT_EQ(j["rows"].size(), 14u);
  EXPECT_TRUE(j["rows"][0]["end_worst"].is_null());
  EXPECT_EQ(j["rows"][1]["geodesics"], "connection");
}

// ellis_geodesic's closed-form sweep (elliptic integrals) against tanh-sinh quadrature of
// dphi/dl = L / (r sqrt(r^2 - L^2)) itself, r = sqrt(l^2 + b^2) (in l, or in w = sqrt(l - l_t)
// about a turning point l_t: not ellis_geodesic's substitution), and its length against ds/dl = r /
// sqrt(r^2 - L^2), over both branches (L < b through the throat, L > b turned back or, from sheet
// B, straight out) and starts on both sheets.
TEST(ClosedForms, EllisSweepMatchesQuadrature) {
  const double b = 1.3, l_max = 5;
  boost::math::quadrature::tanh_sinh<double> quadrature;
  int checked = 0;
  for (const double L : {0.05, 0.4, 0.9, 1.25, 1.35, 1.8, 3.0})
    for (const double l0 : {4.0, 2.5, 0.3, -0.7, -3.0}) {
      if (l0 * l0 + b * b < L * L) continue;  // no such geodesic starts there
      SCOPED_TRACE("L " + std::to_string(L) + ", l0 " + std::to_string(l0));
      const auto r = [&](double l) { return std::sqrt(l * l + b * b); };
      const auto dphi = [&](double l) { return L / (r(l) * std::sqrt(r(l) * r(l) - L * L)); };
      const auto ds = [&](double l) { return r(l) / std::sqrt(r(l) * r(l) - L * L); };
      // Where the ray turns (L > b, l0 > 0), at l_t = sqrt(L^2 - b^2), l = l_t + w^2 removes the
      // inverse square root: r^2 - L^2 = w^2 (2 l_t + w^2), and dl = 2 w dw.
      const double lt = L > b ? std::sqrt(L * L - b * b) : 0;
      const auto integral = [&](bool sweep) {
        if (L < b || l0 <= 0)
          return quadrature.integrate(sweep ? std::function<double(double)>(dphi) : ds, -l_max, l0,
                                      1e-13);
        const auto in_w = [&](double w) {
          const double l = lt + w * w;
          return 2 * (sweep ? L : r(l) * r(l)) / (r(l) * std::sqrt(2 * lt + w * w));
        };
        return quadrature.integrate(in_w, 0.0, std::sqrt(l0 - lt), 1e-13) +
               quadrature.integrate(in_w, 0.0, std::sqrt(l_max - lt), 1e-13);
      };
      const bench::EllisGeodesic g = bench::ellis_geodesic(b, l_max, L, l0);
      EXPECT_NEAR(g.phi, integral(true), 1e-10);
      EXPECT_NEAR(g.length, integral(false), 1e-10);
      EXPECT_EQ(g.through, L < b || l0 <= 0);
      ++checked;
    }
  EXPECT_GT(checked, 25);
  // Radial: no sweep, the length from l0 to the far mouth.
  const bench::EllisGeodesic radial = bench::ellis_geodesic(b, l_max, 0, 2);
  EXPECT_EQ(radial.phi, 0);
  EXPECT_DOUBLE_EQ(radial.length, 2 + l_max);
  EXPECT_TRUE(radial.through);
  // The bench rows' rays (b 1, l_max 6, from l = 3): the Simpson values of
  // tests/tracer/ellis_space_test.cpp, docs/metric_spaces.md.
  EXPECT_NEAR(bench::ellis_geodesic(1, 6, 0.5, 3).phi, 1.4415, 5e-5);
  EXPECT_NEAR(bench::ellis_geodesic(1, 6, 0.5, 3).length, 9.3754, 5e-5);
  EXPECT_NEAR(bench::ellis_geodesic(1, 6, 1.5, 3).phi, 2.8659, 5e-5);
  EXPECT_NEAR(bench::ellis_geodesic(1, 6, 1.5, 3).length, 9.7206, 5e-5);
  // The throat's circular orbit reaches no mouth; a start inside the turning radius is no start.
  EXPECT_THROW(bench::ellis_geodesic(b, l_max, b, 2), Error);
  EXPECT_THROW(bench::ellis_geodesic(b, l_max, 3.0, 0.5), Error);
  EXPECT_THROW(bench::ellis_geodesic(b, l_max, 0.5, l_max), Error);
}

}  // namespace
}  // namespace spacemesh::test
