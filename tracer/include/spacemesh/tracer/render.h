// Turning per-pixel ray hits into an in-memory picture and per-pixel float layers; io writes them.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/image.h"

namespace spacemesh {

enum class ShadeKind { kChecker, kPosition, kBoundary, kDepth, kSteps, kTexture };

struct ShadeSpec {
  ShadeKind kind = ShadeKind::kChecker;
  RgbImage texture;  // for kTexture: equirectangular, longitude across and latitude down
};

// Colours for rays that did not reach a boundary.
inline constexpr uint8_t kMaxStepsColor[3] = {255, 0, 255};
inline constexpr uint8_t kDegenerateColor[3] = {255, 0, 0};

// The checkerboard: squares of kCheckerCellDegrees in the polar angle theta (from +z) and the
// azimuth phi of the hit point seen from its boundary's centre (the mean chart position of that
// boundary's vertices).
inline constexpr double kCheckerCellDegrees = 15.0;
int checker_parity(const Vec3& chart_hit, const Vec3& boundary_centre);
// The checker shade's colour (3 bytes into rgb) of a hit at chart_hit on boundary `boundary_id`:
// the boundary's palette colour, darkened on odd squares. Shared by shade_hits and by pictures
// made without a walk (the exact image of the fidelity figure).
void checker_colour(int32_t boundary_id, const Vec3& chart_hit, const Vec3& boundary_centre,
                    uint8_t* rgb);

// Chart centre of every boundary id (index = id), from the boundary faces' vertices.
std::vector<Vec3> boundary_centres(const PackedMesh& mesh);

// Shades width x height hits (row-major, top row first). Throws Error naming `texture` for the
// texture shade without a texture.
RgbImage shade_hits(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width, int height,
                    const ShadeSpec& shade);

// Per-pixel floats of a render, in this order: embedding.{x,y,z,w}, chart.{x,y,z}, boundary,
// length, crossings, status (1 boundary, 2 max_steps, 3 degenerate, 5 object), object (the
// scene's object index); the positions are NaN where the ray reached neither a boundary nor an
// object, boundary where it reached no boundary and object where it met no object.
inline constexpr int kHitLayerCount = 12;
FloatImage hit_layers(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width,
                      int height);

}  // namespace spacemesh
