// Small fixed-size vectors of the whole project: chart points and vectors (Vec3) and R^4 points
// (Vec4), with the few operations every layer needs. Plain std::array so that they copy into
// kernel buffers and file records without conversion; Eigen is for the linear algebra.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace spacemesh {

using Vec3 = std::array<double, 3>;
using Vec4 = std::array<double, 4>;

template <size_t N>
std::array<double, N> add(const std::array<double, N>& a, const std::array<double, N>& b) {
  std::array<double, N> r{};
  for (size_t k = 0; k < N; ++k) r[k] = a[k] + b[k];
  return r;
}

template <size_t N>
std::array<double, N> sub(const std::array<double, N>& a, const std::array<double, N>& b) {
  std::array<double, N> r{};
  for (size_t k = 0; k < N; ++k) r[k] = a[k] - b[k];
  return r;
}

template <size_t N>
std::array<double, N> scale(const std::array<double, N>& a, double s) {
  std::array<double, N> r{};
  for (size_t k = 0; k < N; ++k) r[k] = a[k] * s;
  return r;
}

template <size_t N>
double dot(const std::array<double, N>& a, const std::array<double, N>& b) {
  double s = 0;
  for (size_t k = 0; k < N; ++k) s += a[k] * b[k];
  return s;
}

template <size_t N>
double norm(const std::array<double, N>& a) {
  return std::sqrt(dot(a, a));
}

// a / |a|; a zero vector stays zero (callers that must refuse it check the norm first).
template <size_t N>
std::array<double, N> normalized(const std::array<double, N>& a) {
  const double n = norm(a);
  return n > 0 ? scale(a, 1.0 / n) : a;
}

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace spacemesh
