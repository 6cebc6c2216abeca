// What each walk reads, in bytes per tet (issue 17's memory targets): the kernel records of its
// precision, the face-boundary ids and, for a smooth model, the per-tet smooth records (the
// vertex normals in each tet's own terms). Vertex data counts where a walk reads it, spread over
// the tets; the walks of walk.h and walk_smooth.h read none (positions are barycentric, and the
// normals are folded into the per-tet records), so it is 0 for both today.
#pragma once

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh {

struct WalkFootprint {
  double bases = 0;          // the kernel's base records in the walk's precision
  double face_boundary = 0;  // boundary ids of the faces
  double smooth = 0;         // smooth-model records (0 for the flat walk)
  double vertex_data = 0;    // vertex data the walk reads, amortised per tet
  double total() const { return bases + face_boundary + smooth + vertex_data; }
};

// The footprint of a walk of `mesh` in `precision`, `geodesics` and `layout`, per tet. In the
// compact layout `bases` is the one sm_tet_compact record per tet; Error (usage) for a layout that
// cannot walk `geodesics` (require_layout_supports).
WalkFootprint walk_footprint(const PackedMesh& mesh, Precision precision,
                             GeodesicModel geodesics = GeodesicModel::kFlat,
                             WalkLayout layout = WalkLayout::kBases);

}  // namespace spacemesh
