#include "spacemesh/tracer/object_shading.h"

#include <algorithm>
#include <cmath>

#include "spacemesh/tracer/render.h"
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

namespace {

// Axis 0 and 1 of a frame whose axis 2 is the unit vector `z` (pattern_frame's rule).
PatternFrame frame_with_axis(const Vec3& origin, const Vec3& z) {
  const Vec3 seed = std::abs(z[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 x = normalized(sub(seed, scale(z, dot(seed, z))));
  return {origin, {x, cross(z, x), z}};
}

Vec3 in_frame(const PatternFrame& f, const Vec3& p) {
  const Vec3 q = sub(p, f.origin);
  return {dot(q, f.axes[0]), dot(q, f.axes[1]), dot(q, f.axes[2])};
}

}  // namespace

PatternFrame pattern_frame(const SceneObject& o) {
  switch (o.shape) {
    case ObjectShape::kSphere:
    case ObjectShape::kEllipsoid:  // a local sphere: the pattern is laid out in the chart
      return {o.center, {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};
    case ObjectShape::kBox:
    case ObjectShape::kMesh:
      return {o.center, o.axes};
    case ObjectShape::kCylinder:
      // A local one: its turned tet frame's chart images (as a local box's), from one end.
      if (o.frame == ObjectFrame::kLocal) return {o.from, o.axes};
      return frame_with_axis(o.from, normalized(sub(o.to, o.from)));
    case ObjectShape::kDisc:
      if (o.frame == ObjectFrame::kLocal) return {o.center, o.axes};
      return frame_with_axis(o.center, normalized(o.normal));
  }
  return {o.center, o.axes};
}

Vec3 object_surface_colour(const SceneObject& o, const Vec3& p, const Vec3& normal) {
  switch (o.pattern) {
    case SceneObject::Pattern::kPlain:
      return o.color;
    case SceneObject::Pattern::kChecker: {
      const double s = o.checker_size;
      // The cube that holds the point just behind the surface; cube 0 is centred on the origin.
      const Vec3 q = in_frame(pattern_frame(o), sub(p, scale(normal, 1e-4 * s)));
      long parity = 0;
      for (int c = 0; c < 3; ++c) parity += static_cast<long>(std::floor(q[c] / s + 0.5));
      return (parity % 2 + 2) % 2 == 0 ? o.color : o.checker_color2;
    }
    case SceneObject::Pattern::kTexture: {
      if (!o.texture || o.texture->width < 1 || o.texture->height < 1)
        throw Error("object '" + o.name + "': texture " + o.texture_file + " is not loaded");
      const Vec3 q = in_frame(pattern_frame(o), p);
      const double phi = std::atan2(q[1], q[0]);
      double theta = 0;
      switch (o.shape) {
        case ObjectShape::kCylinder: {
          const double length = o.frame == ObjectFrame::kLocal ? dot(sub(o.to, o.from), o.axes[2])
                                                               : norm(sub(o.to, o.from));
          theta = M_PI * (1 - std::clamp(q[2] / length, 0.0, 1.0));
          break;
        }
        case ObjectShape::kDisc:
          theta = M_PI * std::clamp(std::hypot(q[0], q[1]) / o.radius, 0.0, 1.0);
          break;
        default: {
          const double r = norm(q);
          theta = r > 0 ? std::acos(std::clamp(q[2] / r, -1.0, 1.0)) : 0.0;
        }
      }
      const std::array<double, 3> t = sample_equirectangular(*o.texture, theta, phi);
      return {t[0], t[1], t[2]};
    }
  }
  return o.color;
}

std::array<uint8_t, 3> object_colour(const PackedMesh& mesh, const ObjectIndex& index,
                                     const RayHit& hit) {
  const ObjectHit o = object_hit(mesh, index, hit);
  const Vec3 colour =
      object_surface_colour(index.objects[static_cast<size_t>(o.object)], o.chart, o.normal);
  const double light = kObjectAmbient + (1 - kObjectAmbient) * o.cosine;
  std::array<uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<uint8_t>(std::lround(255 * std::clamp(colour[c] * light, 0.0, 1.0)));
  return rgb;
}

}  // namespace spacemesh
