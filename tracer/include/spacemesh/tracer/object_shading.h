// Colours for the pixels whose rays met an object: the object's colour lit by a headlight.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/image.h"

namespace spacemesh {

// The headlight: light that arrives back along each ray's own geodesic (no light transport in
// curved space is simulated: no shadows, no light sources, no light bending of its own). A pixel
// on an object gets colour * (kObjectAmbient + (1 - kObjectAmbient) cos), cos being the angle
// between the ray's arrival direction and the surface normal in the space's metric at the hit
// (ObjectHit::cosine), so a ball looks round however the space bends its rays.
inline constexpr double kObjectAmbient = 0.15;

// The headlit colour of one object hit (status kObject), as sRGB codes.
std::array<uint8_t, 3> object_colour(const PackedMesh& mesh, const ObjectIndex& index,
                                     const RayHit& hit);

// Overwrites, in `image` (width x height, as shade_hits made it), every pixel whose hit is an
// object hit; the other pixels keep their shade.
void shade_objects(const PackedMesh& mesh, const ObjectIndex& index,
                   const std::vector<RayHit>& hits, RgbImage& image);

}  // namespace spacemesh
