// Extrusion recipes (blackhole-extruded, wormhole-extruded, cubic-wormhole, hypercone-extruded):
// entries of the space registry (meshing/src/space_registry.cpp) whose builders use
// meshing/extrude.h. generate_space builds them like any other space; these reach them directly.
#pragma once

#include <vector>

#include "spacemesh/meshing/spaces.h"

namespace spacemesh {

// The registry entries marked extrusion_recipe, in registry order.
const std::vector<SpaceInfo>& extrusion_recipes();

// Builds a recipe's mesh (chart, embedding, tets, neighbours, boundary faces, prism record,
// metadata). generate_space runs the checks afterwards.
SpaceMesh build_extrusion_recipe(const SpaceSpec& spec, const GenerateOptions& options);

}  // namespace spacemesh
