// Bytes per tet of what the walks read, from the kernel structs themselves, so that a change of
// record layout changes the reported figure with it.
#include "spacemesh/tracer/footprint.h"

#include "kernel_buffers.h"

namespace spacemesh {
namespace {

template <typename K>
WalkFootprint footprint(const PackedMesh& mesh, GeodesicModel geodesics, WalkLayout layout) {
  WalkFootprint f;
  const double tets = static_cast<double>(mesh.tet_count());
  if (!(tets > 0)) return f;
  f.bases = layout == WalkLayout::kCompact
                ? static_cast<double>(sizeof(typename K::sm_tet_compact))
                : static_cast<double>(mesh.bases.size() * sizeof(typename K::sm_base)) / tets;
  f.face_boundary = static_cast<double>(mesh.face_boundary.size() * sizeof(int32_t)) / tets;
  if (geodesics == GeodesicModel::kConnection)
    f.smooth = sizeof(typename K::sm_tet_connection);
  else if (geodesics != GeodesicModel::kFlat)
    f.smooth = sizeof(typename K::sm_tet_smooth);
  return f;
}

}  // namespace

WalkFootprint walk_footprint(const PackedMesh& mesh, Precision precision, GeodesicModel geodesics,
                             WalkLayout layout) {
  require_layout_supports(layout, geodesics);
  return precision == Precision::kFloat ? footprint<KernelFloat>(mesh, geodesics, layout)
                                        : footprint<KernelDouble>(mesh, geodesics, layout);
}

}  // namespace spacemesh
