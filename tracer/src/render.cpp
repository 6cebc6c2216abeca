#include "spacemesh/tracer/render.h"

#include <algorithm>
#include <cmath>

#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

struct Angles {
  double theta, phi;  // polar angle from +z in [0, pi], azimuth in (-pi, pi]
};

Angles angles_about(const Vec3& p, const Vec3& centre) {
  const double x = p[0] - centre[0], y = p[1] - centre[1], z = p[2] - centre[2];
  const double r = std::sqrt(x * x + y * y + z * z);
  return {r > 0 ? std::acos(std::clamp(z / r, -1.0, 1.0)) : 0.0, std::atan2(y, x)};
}

// Distinct, bright colours for boundary ids; ids past the table cycle.
constexpr uint8_t kPalette[][3] = {{90, 170, 255}, {255, 150, 40}, {120, 220, 100},
                                   {230, 90, 200}, {240, 230, 80}, {80, 220, 220}};
const uint8_t* palette(int32_t id) {
  const int n = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);
  return kPalette[((id % n) + n) % n];
}

void put(uint8_t* px, double r, double g, double b) {
  px[0] = static_cast<uint8_t>(std::lround(255 * std::clamp(r, 0.0, 1.0)));
  px[1] = static_cast<uint8_t>(std::lround(255 * std::clamp(g, 0.0, 1.0)));
  px[2] = static_cast<uint8_t>(std::lround(255 * std::clamp(b, 0.0, 1.0)));
}

}  // namespace

int checker_parity(const Vec3& chart_hit, const Vec3& boundary_centre) {
  const Angles a = angles_about(chart_hit, boundary_centre);
  const double cell = kCheckerCellDegrees * M_PI / 180.0;
  const long i = static_cast<long>(std::floor(a.theta / cell));
  const long j = static_cast<long>(std::floor((a.phi + M_PI) / cell));
  return static_cast<int>(((i + j) % 2 + 2) % 2);
}

void checker_colour(int32_t boundary_id, const Vec3& chart_hit, const Vec3& boundary_centre,
                    uint8_t* rgb) {
  const uint8_t* base_colour = palette(boundary_id);
  const double scale = checker_parity(chart_hit, boundary_centre) ? 1.0 : 0.3;
  put(rgb, scale * base_colour[0] / 255.0, scale * base_colour[1] / 255.0,
      scale * base_colour[2] / 255.0);
}

std::vector<Vec3> boundary_centres(const PackedMesh& mesh) {
  int32_t max_id = static_cast<int32_t>(mesh.boundary_names.size()) - 1;
  for (int32_t id : mesh.face_boundary) max_id = std::max(max_id, id);
  std::vector<Vec3> sums(max_id + 1, Vec3{0, 0, 0});
  std::vector<double> counts(max_id + 1, 0);
  for (size_t half_face = 0; half_face < mesh.face_boundary.size(); ++half_face) {
    const int32_t id = mesh.face_boundary[half_face];
    if (id < 0) continue;
    const Tet& tet = mesh.tets[half_face / 4];
    const int face = static_cast<int>(half_face % 4);
    for (int v = 0; v < 4; ++v) {
      if (v == face) continue;  // face f is opposite local vertex f
      for (int c = 0; c < 3; ++c) sums[id][c] += mesh.chart[tet[v]][c];
      counts[id] += 1;
    }
  }
  for (size_t id = 0; id < sums.size(); ++id)
    if (counts[id] > 0)
      for (int c = 0; c < 3; ++c) sums[id][c] /= counts[id];
  return sums;
}

RgbImage shade_hits(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width, int height,
                    const ShadeSpec& shade) {
  if (hits.size() != static_cast<size_t>(width) * height)
    throw Error("shade_hits: " + std::to_string(hits.size()) + " hits for a " +
                std::to_string(width) + "x" + std::to_string(height) + " image");
  RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.assign(3 * hits.size(), 0);
  const std::vector<Vec3> centres = boundary_centres(mesh);
  const RgbImage& texture = shade.texture;
  if (shade.kind == ShadeKind::kTexture &&
      (texture.width < 1 || texture.height < 1 ||
       texture.pixels.size() != 3 * static_cast<size_t>(texture.width) * texture.height))
    throw Error("texture: the texture shade needs a non-empty RGB image, got " +
                std::to_string(texture.width) + "x" + std::to_string(texture.height));

  // Ranges for the normalised shades.
  Vec4 lower{INFINITY, INFINITY, INFINITY, INFINITY},
      upper{-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (const Vec4& p : mesh.embedding)
    for (int c = 0; c < 4; ++c) {
      lower[c] = std::min(lower[c], p[c]);
      upper[c] = std::max(upper[c], p[c]);
    }
  double max_length = 0;
  int32_t max_crossings = 0;
  for (const RayHit& h : hits)
    if (h.status == RayStatus::kBoundary) {
      max_length = std::max(max_length, h.length);
      max_crossings = std::max(max_crossings, h.crossings);
    }

  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const RayHit& hit = hits[static_cast<size_t>(y) * width + x];
      uint8_t* px = image.at(x, y);
      if (hit.status != RayStatus::kBoundary) {
        const uint8_t* c = hit.status == RayStatus::kMaxSteps ? kMaxStepsColor : kDegenerateColor;
        std::copy(c, c + 3, px);
        continue;
      }
      const uint8_t* base_colour = palette(hit.boundary_id);
      switch (shade.kind) {
        case ShadeKind::kChecker:
          checker_colour(hit.boundary_id, chart_point(mesh, hit.base, hit.position),
                         centres[hit.boundary_id], px);
          break;
        case ShadeKind::kPosition: {
          // As in the dissertation: the colour encodes where in R^4 the ray ended.
          const Vec4 p = embedding_point(mesh, hit.base, hit.position);
          double t[4];
          for (int c = 0; c < 4; ++c)
            t[c] = upper[c] > lower[c] ? (p[c] - lower[c]) / (upper[c] - lower[c]) : 0.5;
          put(px, 0.8 * t[0] + 0.2 * t[3], 0.8 * t[1] + 0.2 * t[3], 0.8 * t[2] + 0.2 * t[3]);
          break;
        }
        case ShadeKind::kBoundary:
          std::copy(base_colour, base_colour + 3, px);
          break;
        case ShadeKind::kDepth: {
          const double t = max_length > 0 ? hit.length / max_length : 0;
          put(px, 1 - t, 1 - t, 1 - t);
          break;
        }
        case ShadeKind::kSteps: {
          const double t =
              max_crossings > 0 ? static_cast<double>(hit.crossings) / max_crossings : 0;
          put(px, t, 1 - std::abs(2 * t - 1), 1 - t);
          break;
        }
        case ShadeKind::kTexture: {
          // Equirectangular: longitude across, latitude down, seen from the boundary's centre.
          const Angles a =
              angles_about(chart_point(mesh, hit.base, hit.position), centres[hit.boundary_id]);
          const int tx = std::clamp(static_cast<int>((a.phi + M_PI) / (2 * M_PI) * texture.width),
                                    0, texture.width - 1);
          const int ty =
              std::clamp(static_cast<int>(a.theta / M_PI * texture.height), 0, texture.height - 1);
          std::copy(texture.at(tx, ty), texture.at(tx, ty) + 3, px);
          break;
        }
      }
    }
  return image;
}

FloatImage hit_layers(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width,
                      int height) {
  if (hits.size() != static_cast<size_t>(width) * height)
    throw Error("hit_layers: " + std::to_string(hits.size()) + " hits for a " +
                std::to_string(width) + "x" + std::to_string(height) + " image");
  const char* const names[kHitLayerCount] = {
      "embedding.x", "embedding.y", "embedding.z", "embedding.w", "chart.x", "chart.y",
      "chart.z",     "boundary",    "length",      "crossings",   "status",  "object"};
  FloatImage image;
  image.width = width;
  image.height = height;
  for (const char* name : names)
    image.channels.push_back({name, std::vector<float>(hits.size(), NAN)});
  auto layer = [&image](int k) -> std::vector<float>& { return image.channels[k].values; };
  for (size_t n = 0; n < hits.size(); ++n) {
    const RayHit& h = hits[n];
    if (h.status == RayStatus::kBoundary || h.status == RayStatus::kObject) {
      const Vec4 e = embedding_point(mesh, h.base, h.position);
      const Vec3 c = chart_point(mesh, h.base, h.position);
      for (int k = 0; k < 4; ++k) layer(k)[n] = static_cast<float>(e[k]);
      for (int k = 0; k < 3; ++k) layer(4 + k)[n] = static_cast<float>(c[k]);
      if (h.status == RayStatus::kBoundary) layer(7)[n] = static_cast<float>(h.boundary_id);
    }
    if (h.status == RayStatus::kObject) layer(11)[n] = static_cast<float>(h.object);
    layer(8)[n] = static_cast<float>(h.length);
    layer(9)[n] = static_cast<float>(h.crossings);
    layer(10)[n] = static_cast<float>(static_cast<int>(h.status));
  }
  return image;
}

}  // namespace spacemesh
