// Summary statistics of a space-mesh for `spacemesh info`.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct HistogramBin {
  double lo, hi;
  size_t count;
};

struct BoundarySummary {
  int32_t id;
  std::string name;
  size_t faces;
  double area;  // in R^4
};

struct MeshInfo {
  size_t vertices = 0, tets = 0, boundary_faces = 0, interior_faces = 0;
  Vec3 chart_min{}, chart_max{};
  Vec4 embedding_min{}, embedding_max{};
  double chart_volume = 0, embedding_volume = 0;
  std::vector<HistogramBin> min_dihedral_histogram;  // degrees, 10-degree bins
  std::vector<HistogramBin> radius_edge_histogram;
  double worst_min_dihedral_deg = 0, worst_radius_edge = 0;
  std::vector<BoundarySummary> boundaries;
};

MeshInfo mesh_info(const SpaceMesh& mesh);

// Below these, a mesh's R^4 tets are poor enough to bend rays visibly (a steep graph such as
// w = 2 tanh(x/0.05) reaches 0.29 deg and 2296): TetGen bounds the tets' quality in the chart
// only, and the lift to R^4 can flatten them. The built-in spaces' defaults stay above them
// (the black hole's horizon tets, the worst, reach 2.6 deg and 12.6).
inline constexpr double kPoorR4MinDihedralDeg = 1.0;
inline constexpr double kPoorR4RadiusEdge = 50.0;

// A one-line warning naming the worst R^4 quality and the thresholds it passes; empty when the
// mesh is within both.
std::string r4_quality_warning(const MeshInfo& info);

}  // namespace spacemesh
