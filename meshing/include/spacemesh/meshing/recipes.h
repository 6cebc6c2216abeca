// Extrusion recipes (blackhole-extruded, wormhole-extruded, cubic-wormhole, hypercone-extruded)
// plug into generate_space through this seam; they are implemented next to meshing/extrude.h.
#pragma once

#include <vector>

#include "spacemesh/meshing/spaces.h"

namespace spacemesh {

// The recipes' descriptions, listed by list_spaces() after the TetGen spaces.
const std::vector<SpaceInfo>& extrusion_recipes();

// Builds a recipe's mesh (chart, embedding, tets, neighbours, boundary faces, prism record,
// metadata). generate_space runs the checks afterwards.
SpaceMesh build_extrusion_recipe(const SpaceSpec& spec, const GenerateOptions& options);

}  // namespace spacemesh
