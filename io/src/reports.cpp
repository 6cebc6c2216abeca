#include "spacemesh/io/reports.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace spacemesh {

namespace {

nlohmann::json histogram_json(const std::vector<HistogramBin>& bins) {
  nlohmann::json a = nlohmann::json::array();
  for (const HistogramBin& b : bins)
    a.push_back({{"lo", b.lo},
                 {"hi", std::isinf(b.hi) ? nlohmann::json(nullptr) : nlohmann::json(b.hi)},
                 {"count", b.count}});
  return a;
}

}  // namespace

std::string check_report_json(const CheckReport& report, const std::string& file) {
  nlohmann::json j;
  j["file"] = file;
  j["passed"] = report.passed();
  j["seconds"] = report.seconds;
  j["checks"] = nlohmann::json::array();
  for (const CheckResult& r : report.results)
    j["checks"].push_back({{"name", r.name},
                           {"description", r.description},
                           {"applicable", r.applicable},
                           {"passed", r.passed()},
                           {"violations", r.violations},
                           {"offender_kind", r.offender_kind},
                           {"first_offenders", r.first_offenders},
                           {"note", r.note}});
  return j.dump(2);
}

std::string mesh_info_json(const MeshInfo& info, const MeshMetadata& metadata) {
  nlohmann::json j;
  j["space"] = metadata.space;
  j["parameters"] = metadata.parameters;
  j["options"] = metadata.options;
  j["counts"] = {{"vertices", info.vertices},
                 {"tets", info.tets},
                 {"boundary_faces", info.boundary_faces},
                 {"interior_faces", info.interior_faces}};
  j["chart_bbox"] = {{"min", info.chart_min}, {"max", info.chart_max}};
  j["embedding_bbox"] = {{"min", info.embedding_min}, {"max", info.embedding_max}};
  j["chart_volume"] = info.chart_volume;
  j["embedding_volume"] = info.embedding_volume;
  j["quality"] = {{"min_dihedral_deg", histogram_json(info.min_dihedral_histogram)},
                  {"radius_edge_ratio", histogram_json(info.radius_edge_histogram)},
                  {"worst_min_dihedral_deg", info.worst_min_dihedral_deg},
                  {"worst_radius_edge_ratio", info.worst_radius_edge}};
  j["boundaries"] = nlohmann::json::array();
  for (const BoundarySummary& b : info.boundaries)
    j["boundaries"].push_back(
        {{"id", b.id}, {"name", b.name}, {"faces", b.faces}, {"area", b.area}});
  return j.dump(2);
}

std::string mesh_info_text(const MeshInfo& info, const MeshMetadata& metadata) {
  std::ostringstream s;
  s << std::setprecision(6);
  s << "space        " << (metadata.space.empty() ? "(unknown)" : metadata.space);
  for (const auto& [k, v] : metadata.parameters) s << "  " << k << "=" << v;
  s << "\nvertices     " << info.vertices << "\ntets         " << info.tets << "\nfaces        "
    << info.boundary_faces << " boundary, " << info.interior_faces << " interior\n";
  s << "chart bbox   [" << info.chart_min[0] << ", " << info.chart_min[1] << ", "
    << info.chart_min[2] << "] .. [" << info.chart_max[0] << ", " << info.chart_max[1] << ", "
    << info.chart_max[2] << "]\n";
  // A metric space has no embedding (its bbox stays empty); its volume is from the edge lengths.
  const bool embedded = std::isfinite(info.embedding_min[0]);
  if (embedded)
    s << "R^4 bbox     [" << info.embedding_min[0] << ", " << info.embedding_min[1] << ", "
      << info.embedding_min[2] << ", " << info.embedding_min[3] << "] .. [" << info.embedding_max[0]
      << ", " << info.embedding_max[1] << ", " << info.embedding_max[2] << ", "
      << info.embedding_max[3] << "]\n";
  else
    s << "R^4 bbox     none: the geometry is edge lengths (a metric space)\n";
  s << "volume       " << info.chart_volume << " in the chart, " << info.embedding_volume
    << (embedded ? " in R^4\n" : " in the metric\n");
  s << "quality (R^4) worst min dihedral " << info.worst_min_dihedral_deg
    << " deg, worst radius-edge " << info.worst_radius_edge << "\n";
  s << "  min dihedral (deg):";
  for (const HistogramBin& b : info.min_dihedral_histogram)
    s << "  [" << b.lo << "," << b.hi << ") " << b.count;
  s << "\n  radius-edge ratio: ";
  for (const HistogramBin& b : info.radius_edge_histogram)
    s << "  [" << b.lo << "," << b.hi << ") " << b.count;
  s << "\nboundaries\n";
  for (const BoundarySummary& b : info.boundaries)
    s << "  " << b.id << " " << std::left << std::setw(10) << b.name << std::right << " " << b.faces
      << " faces, area " << b.area << "\n";
  return s.str();
}

}  // namespace spacemesh
