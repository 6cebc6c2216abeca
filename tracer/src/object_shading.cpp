#include "spacemesh/tracer/object_shading.h"

#include <algorithm>
#include <cmath>

#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

void shade_objects(const PackedMesh& mesh, const ObjectIndex& index,
                   const std::vector<RayHit>& hits, RgbImage& image) {
  if (hits.size() != static_cast<size_t>(image.width) * image.height ||
      image.pixels.size() != 3 * hits.size())
    throw Error("shade_objects: " + std::to_string(hits.size()) + " hits for a " +
                std::to_string(image.width) + "x" + std::to_string(image.height) + " image");
  parallel_for(hits.size(), [&](size_t n) {
    const RayHit& hit = hits[n];
    if (hit.status != RayStatus::kObject) return;
    const std::array<uint8_t, 3> rgb = object_colour(mesh, index, hit);
    for (int c = 0; c < 3; ++c) image.pixels[3 * n + c] = rgb[c];
  });
}

std::array<uint8_t, 3> object_colour(const PackedMesh& mesh, const ObjectIndex& index,
                                     const RayHit& hit) {
  const ObjectHit o = object_hit(mesh, index, hit);
  const Vec3& colour = index.objects[static_cast<size_t>(o.object)].color;
  const double light = kObjectAmbient + (1 - kObjectAmbient) * o.cosine;
  std::array<uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<uint8_t>(std::lround(255 * std::clamp(colour[c] * light, 0.0, 1.0)));
  return rgb;
}

}  // namespace spacemesh
