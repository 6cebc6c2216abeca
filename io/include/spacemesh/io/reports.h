// Text and JSON renderings of check reports and mesh summaries, for the CLIs.
#pragma once

#include <string>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/mesh_info.h"
#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

std::string check_report_json(const CheckReport& report, const std::string& file);
std::string mesh_info_json(const MeshInfo& info, const MeshMetadata& metadata);
std::string mesh_info_text(const MeshInfo& info, const MeshMetadata& metadata);

}  // namespace spacemesh
