#include "spacemesh/meshing/mesh_info.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "spacemesh/meshing/quality.h"

namespace spacemesh {

MeshInfo mesh_info(const SpaceMesh& mesh) {
  MeshInfo info;
  info.vertices = mesh.chart.size();
  info.tets = mesh.tets.size();
  info.boundary_faces = mesh.boundary_faces.size();
  info.interior_faces = (4 * mesh.tets.size() - mesh.boundary_faces.size()) / 2;
  constexpr double inf = std::numeric_limits<double>::infinity();
  info.chart_min.fill(inf);
  info.chart_max.fill(-inf);
  info.embedding_min.fill(inf);
  info.embedding_max.fill(-inf);
  for (size_t v = 0; v < mesh.chart.size(); ++v) {
    for (int c = 0; c < 3; ++c) {
      info.chart_min[c] = std::min(info.chart_min[c], mesh.chart[v][c]);
      info.chart_max[c] = std::max(info.chart_max[c], mesh.chart[v][c]);
    }
    for (int c = 0; c < 4 && v < mesh.embedding.size(); ++c) {
      info.embedding_min[c] = std::min(info.embedding_min[c], mesh.embedding[v][c]);
      info.embedding_max[c] = std::max(info.embedding_max[c], mesh.embedding[v][c]);
    }
  }
  for (int b = 0; b < 9; ++b) info.min_dihedral_histogram.push_back({10.0 * b, 10.0 * (b + 1), 0});
  const double edges[] = {0.6, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, inf};
  double lo = 0;
  for (double hi : edges) {
    info.radius_edge_histogram.push_back({lo, hi, 0});
    lo = hi;
  }
  info.worst_min_dihedral_deg = 180;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto id = static_cast<int32_t>(t);
    info.chart_volume += chart_volume(mesh, id);
    info.embedding_volume += embedding_volume(mesh, id);
    const TetQuality q = tet_quality(mesh, id);
    info.worst_min_dihedral_deg = std::min(info.worst_min_dihedral_deg, q.min_dihedral_deg);
    info.worst_radius_edge = std::max(info.worst_radius_edge, q.radius_edge_ratio);
    const int bin = std::clamp(static_cast<int>(q.min_dihedral_deg / 10.0), 0, 8);
    ++info.min_dihedral_histogram[bin].count;
    for (HistogramBin& h : info.radius_edge_histogram)
      if (q.radius_edge_ratio >= h.lo && q.radius_edge_ratio < h.hi) {
        ++h.count;
        break;
      }
  }
  for (size_t b = 0; b < mesh.boundary_names.size(); ++b)
    info.boundaries.push_back({static_cast<int32_t>(b), mesh.boundary_names[b], 0, 0.0});
  for (const BoundaryFace& f : mesh.boundary_faces) {
    if (f.boundary_id < 0 || static_cast<size_t>(f.boundary_id) >= info.boundaries.size()) continue;
    ++info.boundaries[f.boundary_id].faces;
    info.boundaries[f.boundary_id].area += embedding_area(mesh, f);
  }
  return info;
}

std::string r4_quality_warning(const MeshInfo& info) {
  if (info.tets == 0) return "";
  const bool dihedral = info.worst_min_dihedral_deg < kPoorR4MinDihedralDeg;
  const bool radius_edge = info.worst_radius_edge > kPoorR4RadiusEdge;
  if (!dihedral && !radius_edge) return "";
  std::ostringstream s;
  s.precision(3);
  s << "poor tet quality in R^4: worst minimum dihedral " << info.worst_min_dihedral_deg
    << " deg (warned below " << kPoorR4MinDihedralDeg << " deg), worst radius-edge ratio "
    << info.worst_radius_edge << " (warned above " << kPoorR4RadiusEdge
    << "); TetGen bounds quality in the chart only, so steep embeddings flatten tets in R^4 and "
       "rays through them bend; a smaller max_edge (measured in R^4) or a gentler embedding "
       "helps";
  return s.str();
}

}  // namespace spacemesh
