// Host (C++) instantiations of the compact-layout walk (walk_compact.h) beside walk_host.h's, in
// the same namespaces, and the records built from the packed bases. Kept out of walk_host.h
// while the walkers do not use the layout (docs/performance.md measures it).
#pragma once

#include <vector>

#include "walk_host.h"

namespace spacemesh::kernel_double {
#define SM_REAL double
#include "walk_compact.h"
#undef SM_REAL
}  // namespace spacemesh::kernel_double

namespace spacemesh::kernel_float {
#define SM_REAL float
#include "walk_compact.h"
#undef SM_REAL
}  // namespace spacemesh::kernel_float

namespace spacemesh {
static_assert(sizeof(kernel_float::sm_tet_compact) == 40, "sm_tet_compact<float> layout");
static_assert(sizeof(kernel_double::sm_tet_compact) == 64, "sm_tet_compact<double> layout");

// One compact record per tet (Compact: kernel_float or kernel_double::sm_tet_compact): slot 0's
// frame, rounded once from the double packed bases, and each face's first cpair.
template <typename Compact>
std::vector<Compact> make_compact_tets(const std::vector<PackedBase>& packed) {
  using R = std::remove_reference_t<decltype(Compact{}.frame0[0])>;
  std::vector<Compact> out(packed.size() / kBasesPerTet);
  parallel_for(out.size(), [&](size_t t) {
    const PackedBase& b = packed[kBasesPerTet * t];
    Compact& c = out[t];
    const double frame[6] = {b.d, b.g, b.h, b.i, b.j, b.k};
    for (int n = 0; n < 6; ++n) c.frame0[n] = static_cast<R>(frame[n]);
    for (int f = 0; f < 4; ++f) c.cpair0[f] = packed[kBasesPerTet * t + 3 * f].cpair;
  });
  return out;
}
}  // namespace spacemesh
