// Colours for the pixels whose rays met an object: the object's colour (plain, checker or
// texture) at the hit, lit by a headlight.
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
// on an object gets colour (object_surface_colour) * (kObjectAmbient + (1 - kObjectAmbient) cos),
// cos being the angle between the ray's arrival direction and the surface normal in the space's
// metric at the hit (ObjectHit::cosine), so a ball looks round however the space bends its rays.
inline constexpr double kObjectAmbient = 0.15;

// An object's own frame in the chart, which its checker and texture are laid out in: an origin
// and a right-handed orthonormal basis. Sphere (and a local sphere, an ellipsoid in the chart):
// its centre, the chart axes. Box: its centre, its
// axes. Mesh: its `center`, its rotated axes (the chart axes without `rotation`). Cylinder: the
// centre of its `from` end, with axis 2 along from -> to. Disc: its centre, with axis 2 along its
// normal. For those two, axis 0 is the chart x axis made orthogonal to axis 2 (the chart y axis
// when axis 2 is within about 25 degrees of x), and axis 1 = axis 2 x axis 0.
struct PatternFrame {
  Vec3 origin{};
  std::array<Vec3, 3> axes{};
};
PatternFrame pattern_frame(const SceneObject& object);

// The unlit colour of `object` at the chart point `p` of its surface, `normal` being the surface's
// unit chart normal there on the side the ray came from (ObjectHit::normal):
//  - plain: object.color;
//  - checker: a solid checker of cubes of edge checker_size in the object's frame, the cube
//    around the frame's origin `color`, its neighbours `checker_color2`, and so on alternately.
//    It is evaluated a hair (1e-4 of a cube) behind the surface along -normal, so a flat face
//    that lies exactly on a cube boundary takes the colour of the cubes behind it;
//  - texture: the texture sampled bilinearly (sample_equirectangular) at (theta, phi) from the
//    shape's parametrisation, with (x, y, z) the point in the object's frame: sphere, box, mesh:
//    the direction from the origin, theta = polar angle from axis 2, phi = atan2(y, x) (an
//    equirectangular map: phi = -180 degrees at the image's left edge, 0 in its middle);
//    cylinder: phi = atan2(y, x) around its axis, theta = 180 degrees (1 - z / length), so the
//    image's top row is at `to` and its bottom row at `from` (the caps take their end's row);
//    disc: phi = atan2(y, x) around the normal, theta = 180 degrees * distance from the centre
//    / radius, so the image's top row is at the centre and its bottom row on the rim.
// Components are colour codes / 255 as for object.color.
Vec3 object_surface_colour(const SceneObject& object, const Vec3& p, const Vec3& normal);

// The headlit colour of one object hit (status kObject), as sRGB codes.
std::array<uint8_t, 3> object_colour(const PackedMesh& mesh, const ObjectIndex& index,
                                     const RayHit& hit);

// Overwrites, in `image` (width x height, as shade_hits made it), every pixel whose hit is an
// object hit; the other pixels keep their shade.
void shade_objects(const PackedMesh& mesh, const ObjectIndex& index,
                   const std::vector<RayHit>& hits, RgbImage& image);

}  // namespace spacemesh
