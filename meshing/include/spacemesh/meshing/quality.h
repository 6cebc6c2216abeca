// Tet quality measured in R^4 (the metric that the tracer sees), not in the chart.
#pragma once

#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct TetQuality {
  double radius_edge_ratio = 0;  // circumradius / shortest edge; sqrt(6)/4 = 0.612 is regular
  double min_dihedral_deg = 0;   // 70.53 is regular
};

TetQuality tet_quality(const SpaceMesh& mesh, int32_t t);
std::vector<TetQuality> all_tet_qualities(const SpaceMesh& mesh);

}  // namespace spacemesh
