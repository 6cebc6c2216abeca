// Host side: the walk kernel's per-base records built from the packed bases. Kept apart from
// walk_host.h so that a translation unit with its own instance of walk.h (the bounds-check test)
// can build records without pulling in the library's instances.
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/connection.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {
// A ray start in the kernel's struct (Start: sm_ray_start of either instance), rounded once.
template <typename Start>
Start make_kernel_start(const RayStart& ray) {
  using R = decltype(Start{}.u);
  Start s;
  s.u = static_cast<R>(ray.position[0]);
  s.v = static_cast<R>(ray.position[1]);
  s.w = static_cast<R>(ray.position[2]);
  s.du = static_cast<R>(ray.direction[0]);
  s.dv = static_cast<R>(ray.direction[1]);
  s.dw = static_cast<R>(ray.direction[2]);
  s.max_length = static_cast<R>(ray.max_length);
  s.base = ray.base;
  s.padding = 0;
  return s;
}

// The kernel's per-base records (walk.h's sm_base, in either precision) from the packed bases:
// the frame, its reciprocals and the apex-height ratio across the base face, computed in double
// and then rounded once. Base is kernel_double::sm_base or kernel_float::sm_base (or another
// instance of walk.h with the same fields).
template <typename Base>
std::vector<Base> make_kernel_bases(const std::vector<PackedBase>& packed) {
  using R = decltype(Base{}.d);
  std::vector<Base> out(packed.size());
  parallel_for(packed.size(), [&](size_t n) {
    const PackedBase& b = packed[n];
    Base& k = out[n];
    k.d = static_cast<R>(b.d);
    k.g = static_cast<R>(b.g);
    k.h = static_cast<R>(b.h);
    k.i = static_cast<R>(b.i);
    k.j = static_cast<R>(b.j);
    k.k = static_cast<R>(b.k);
    k.inv_d = static_cast<R>(1.0 / b.d);
    k.inv_h = static_cast<R>(1.0 / b.h);
    const bool inside = b.cpair >= 0 && static_cast<size_t>(b.cpair) < packed.size();
    k.k_ratio = inside ? static_cast<R>(b.k / packed[static_cast<size_t>(b.cpair)].k) : R(0);
    k.cpair = b.cpair;
  });
  return out;
}

// The kernel's per-tet smooth records (walk_smooth.h's sm_tet_smooth, in either precision) from
// the double records, rounded once.
template <typename Smooth>
std::vector<Smooth> make_kernel_smooth(const std::vector<SmoothTet>& records) {
  using R = std::remove_reference_t<decltype(Smooth{}.normal[0])>;
  std::vector<Smooth> out(records.size());
  parallel_for(records.size(), [&](size_t n) {
    const SmoothTet& r = records[n];
    Smooth& k = out[n];
    for (int i = 0; i < 4; ++i) {
      k.normal[i] = static_cast<R>(r.normal[i]);
      k.hinge_cos[i] = static_cast<R>(r.hinge_cos[i]);
      k.hinge_sin[i] = static_cast<R>(r.hinge_sin[i]);
    }
    for (int i = 0; i < 16; ++i) k.tangent[i] = static_cast<R>(r.tangent[i]);
    k.carry = r.carry;
  });
  return out;
}

// The kernel's quadratic-normal records (walk_smooth_quadratic.h), rounded once.
template <typename Smooth>
std::vector<Smooth> make_kernel_smooth_quadratic(const std::vector<SmoothQuadraticTet>& records) {
  using R = std::remove_reference_t<decltype(Smooth{}.normal[0])>;
  std::vector<Smooth> out(records.size());
  parallel_for(records.size(), [&](size_t n) {
    const SmoothQuadraticTet& r = records[n];
    Smooth& k = out[n];
    for (int i = 0; i < 10; ++i) k.normal[i] = static_cast<R>(r.normal[i]);
    for (int i = 0; i < 40; ++i) k.tangent[i] = static_cast<R>(r.tangent[i]);
    for (int i = 0; i < 4; ++i) {
      k.hinge_cos[i] = static_cast<R>(r.hinge_cos[i]);
      k.hinge_sin[i] = static_cast<R>(r.hinge_sin[i]);
    }
    k.carry = r.carry;
  });
  return out;
}

// The kernel's connection records (walk_connection.h), rounded once.
template <typename Connection>
std::vector<Connection> make_kernel_connection(const std::vector<ConnectionTet>& records) {
  using R = std::remove_reference_t<decltype(Connection{}.corner[0])>;
  std::vector<Connection> out(records.size());
  parallel_for(records.size(), [&](size_t n) {
    const ConnectionTet& r = records[n];
    Connection& k = out[n];
    for (int i = 0; i < 12; ++i) k.corner[i] = static_cast<R>(r.corner[i]);
    for (int i = 0; i < 9; ++i) k.inverse[i] = static_cast<R>(r.inverse[i]);
    for (int i = 0; i < 24; ++i) k.metric[i] = static_cast<R>(r.metric[i]);
    for (int i = 0; i < 72; ++i) k.christoffel[i] = static_cast<R>(r.christoffel[i]);
    for (int i = 0; i < 72; ++i) k.gradient[i] = static_cast<R>(r.gradient[i]);
    for (int i = 0; i < 216; ++i)
      k.christoffel_gradient[i] = static_cast<R>(r.christoffel_gradient[i]);
  });
  return out;
}
}  // namespace spacemesh
