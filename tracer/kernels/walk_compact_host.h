// Host (C++) instantiations of the compact-layout walk (walk_compact.h) beside walk_host.h's, in
// the same namespaces, and the records built from the packed bases. Kept out of walk_host.h
// while the walkers do not use the layout (docs/performance.md measures it).
#pragma once

#include <vector>

#include "walk_host.h"

#define SM_INSTANCE_HEADER "walk_compact.h"
#include "walk_instances.h"
#undef SM_INSTANCE_HEADER

namespace spacemesh {
static_assert(sizeof(kernel_float::sm_tet_compact) == 96, "sm_tet_compact<float> layout");
static_assert(sizeof(kernel_double::sm_tet_compact) == 176, "sm_tet_compact<double> layout");

// One compact record per tet (Compact: kernel_float or kernel_double::sm_tet_compact): slot 0's
// frame and the reciprocals, computed in double from the packed bases and rounded once, and each
// face's first cpair.
template <typename Compact>
std::vector<Compact> make_compact_tets(const std::vector<PackedBase>& packed) {
  using R = std::remove_reference_t<decltype(Compact{}.frame0[0])>;
  std::vector<Compact> out(packed.size() / kBasesPerTet);
  parallel_for(out.size(), [&](size_t t) {
    const PackedBase* bases = &packed[kBasesPerTet * t];
    Compact& c = out[t];
    const double frame[6] = {bases[0].d, bases[0].g, bases[0].h,
                             bases[0].i, bases[0].j, bases[0].k};
    for (int n = 0; n < 6; ++n) c.frame0[n] = static_cast<R>(frame[n]);
    for (int s = 0; s < kBasesPerTet; ++s) {
      const int32_t a = kernel_double::sm_slot_vertices[4 * s];
      const int32_t b = kernel_double::sm_slot_vertices[4 * s + 1];
      c.inv_edge[kernel_double::sm_edge_index[4 * a + b]] = static_cast<R>(1.0 / bases[s].d);
    }
    for (int f = 0; f < 4; ++f) {
      const PackedBase& first = bases[3 * f];
      c.inv_two_area[f] = static_cast<R>(1.0 / (first.d * first.h));
      c.inv_height[f] = static_cast<R>(1.0 / first.k);
      c.cpair0[f] = first.cpair;
    }
  });
  return out;
}
}  // namespace spacemesh
