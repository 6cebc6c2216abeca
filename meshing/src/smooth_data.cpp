// Rules and R^4 geometry of the per-vertex smooth data (smooth_data.h).
#include "spacemesh/meshing/smooth_data.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace spacemesh {

namespace {

double det3(const double (&m)[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

bool all_finite(const Vec4& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool all_nan(const Vec4& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isnan(x); });
}

std::string text(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

Vec4 hyperplane_normal(const Vec4& a, const Vec4& b, const Vec4& c) {
  // n_k is the cofactor of row k in the last column of [a b c x], so that
  // det(a, b, c, x) = n . x and det(a, b, c, n) = |n|^2 >= 0.
  Vec4 n{};
  for (int k = 0; k < 4; ++k) {
    double minor[3][3];
    for (int row = 0, r = 0; row < 4; ++row) {
      if (row == k) continue;
      minor[r][0] = a[row];
      minor[r][1] = b[row];
      minor[r][2] = c[row];
      ++r;
    }
    n[k] = ((k + 3) % 2 == 0 ? 1.0 : -1.0) * det3(minor);
  }
  const double length = norm(n);
  return length > 0 && std::isfinite(length) ? scale(n, 1.0 / length) : Vec4{0, 0, 0, 0};
}

std::string vertex_smooth_data_problem(const Vec4* normal, const std::array<Vec4, 3>* jacobian) {
  bool undefined = false, defined = false;
  if (normal) {
    if (all_nan(*normal))
      undefined = true;
    else if (all_finite(*normal))
      defined = true;
    else
      return "the normal mixes NaN or Inf with numbers (all four NaN marks a vertex without one)";
  }
  if (jacobian) {
    const bool nan = std::all_of(jacobian->begin(), jacobian->end(), all_nan);
    const bool finite = std::all_of(jacobian->begin(), jacobian->end(), all_finite);
    if (!nan && !finite)
      return "the Jacobian mixes NaN or Inf with numbers (all twelve NaN marks a vertex without "
             "one)";
    undefined = undefined || nan;
    defined = defined || finite;
  }
  // A normal without a Jacobian is valid: where the embedding's Jacobian is infinite but the
  // hypersurface is smooth (the black hole's horizon) the normal has a limit and the Jacobian
  // does not. A Jacobian without a normal is not: the normal follows from the Jacobian.
  const bool normal_missing = normal && all_nan(*normal);
  const bool jacobian_missing =
      jacobian && std::all_of(jacobian->begin(), jacobian->end(), all_nan);
  if (undefined && defined && normal_missing)
    return "the vertex has a Jacobian but no normal (all-NaN), which the Jacobian determines";
  if (normal_missing || !normal) return "";
  if (jacobian_missing) jacobian = nullptr;
  const double length = norm(*normal);
  if (!(std::abs(length - 1) <= kNormalUnitTolerance))
    return "the normal is not unit: its length is " + text(length) + " (tolerance " +
           text(kNormalUnitTolerance) + ")";
  if (!jacobian) return "";
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double column = norm((*jacobian)[i]);
    const double along = dot(*normal, (*jacobian)[i]);
    if (!(std::abs(along) <= kNormalJacobianTolerance * column))
      return std::string("the normal is not orthogonal to the Jacobian column J_") + kAxis[i] +
             ": n . J_" + kAxis[i] + " = " + text(along) + " with |J_" + kAxis[i] +
             "| = " + text(column) + " (relative tolerance " + text(kNormalJacobianTolerance) + ")";
  }
  const Vec4 oriented = hyperplane_normal((*jacobian)[0], (*jacobian)[1], (*jacobian)[2]);
  if (norm(oriented) == 0) return "the Jacobian is singular but the normal is not all-NaN";
  if (!(dot(oriented, *normal) > 0))
    return "the normal points against the orientation of the Jacobian: det(J_x, J_y, J_z, n) "
           "<= 0";
  return "";
}

}  // namespace spacemesh
