// Turning per-pixel ray hits into an in-memory picture and per-pixel float layers; io writes them.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/image.h"

namespace spacemesh {

struct ObjectIndex;  // tracer/scene.h

enum class ShadeKind { kChecker, kPosition, kBoundary, kDepth, kSteps, kTexture };

struct ShadeSpec {
  ShadeKind kind = ShadeKind::kChecker;
  // For kTexture: equirectangular sky images, longitude across and latitude down, seen from the
  // centre of the boundary they are on (the checker's angles), sampled bilinearly (see
  // sample_equirectangular). `texture` is the image of every boundary without one of its own in
  // `boundary_textures`; a boundary with neither is shaded with the checker.
  RgbImage texture;
  std::map<int32_t, RgbImage> boundary_textures;
  // The sky turned by roll about +x, then pitch about +y, then yaw about +z (chart axes at the
  // boundary's centre), degrees: a yaw of 90 moves what was seen along +x to +y.
  std::array<double, 3> sky_yaw_pitch_roll_degrees{0, 0, 0};
  // The scene's objects (object_shading.h), when the walker had any: object hits take their
  // object's headlit colour, inside supersampled pixels too. Must outlive the shading call.
  const ObjectIndex* objects = nullptr;
};

// sRGB transfer (IEC 61966-2-1) for values in [0, 1].
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);

// The colour (sRGB-encoded, 0..1 per channel) of an equirectangular image in the direction of
// polar angle theta (from +z, 0..pi; rows) and azimuth phi (-pi..pi; columns, -pi at the left
// edge): bilinear between the four nearest texel centres, blended in linear light, wrapping
// around in longitude and clamped to the first and last row at the poles.
std::array<double, 3> sample_equirectangular(const RgbImage& image, double theta, double phi);

// Colours for rays that did not reach a boundary.
inline constexpr uint8_t kMaxStepsColor[3] = {255, 0, 255};
inline constexpr uint8_t kDegenerateColor[3] = {255, 0, 0};
// A ray that walked its --max-length without meeting anything: the dark of a closed space's
// far distance, not an error colour.
inline constexpr uint8_t kLengthColor[3] = {12, 12, 24};
inline constexpr uint8_t kBackgroundColor[3] = {0, 0, 0};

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
// texture shade without a texture. A pixel whose ray was never walked (status kOutside: outside
// a fisheye's circle) gets kBackgroundColor.
RgbImage shade_hits(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width, int height,
                    const ShadeSpec& shade);
// Shades `samples` hits per pixel (pixel-major, as trace_frame makes them) and averages each
// pixel's colours in linear light: an edge half covered by black and half by white is then as
// bright as a 50% grey patch looks, where averaging the sRGB codes would make it darker. The
// depth and steps shades are normalised over all samples. samples == 1 is shade_hits.
RgbImage shade_samples(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width,
                       int height, int samples, const ShadeSpec& shade);

// Per-pixel floats of a render, in this order: embedding.{x,y,z,w}, chart.{x,y,z}, boundary,
// length, crossings, status (1 boundary, 2 max_steps, 3 degenerate, 4 outside a fisheye's circle,
// 5 object), object (the scene's object index); the positions are NaN where the ray reached
// neither a boundary nor an object, boundary where it reached no boundary and object where it met
// no object.
inline constexpr int kHitLayerCount = 12;
FloatImage hit_layers(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width,
                      int height);

}  // namespace spacemesh
