#include "spacemesh/tracer/render.h"

#include <algorithm>
#include <cmath>

#include "spacemesh/tracer/object_shading.h"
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

// The sRGB decoding of every 8-bit code, for averaging samples.
const std::array<double, 256>& linear_of_code() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int c = 0; c < 256; ++c) t[c] = srgb_to_linear(c / 255.0);
    return t;
  }();
  return table;
}

// R^T v for R = Rz(yaw) Ry(pitch) Rx(roll): the direction in the unturned sky's frame.
struct SkyTurn {
  double m[3][3];
  explicit SkyTurn(const std::array<double, 3>& degrees) {
    const double y = degrees[0] * M_PI / 180, p = degrees[1] * M_PI / 180,
                 r = degrees[2] * M_PI / 180;
    const double cy = std::cos(y), sy = std::sin(y), cp = std::cos(p), sp = std::sin(p),
                 cr = std::cos(r), sr = std::sin(r);
    const double rot[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                              {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                              {-sp, cp * sr, cp * cr}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = rot[j][i];
  }
  Vec3 apply(const Vec3& v) const {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
  }
};

void require_texture(const RgbImage& texture) {
  if (texture.width < 1 || texture.height < 1 ||
      texture.pixels.size() != 3 * static_cast<size_t>(texture.width) * texture.height)
    throw Error("texture: the texture shade needs a non-empty RGB image, got " +
                std::to_string(texture.width) + "x" + std::to_string(texture.height));
}

}  // namespace

double srgb_to_linear(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

std::array<double, 3> sample_equirectangular(const RgbImage& image, double theta, double phi) {
  const int w = image.width, h = image.height;
  // Texel (i, j) has its centre at u = i + 1/2, v = j + 1/2.
  const double u = (phi + M_PI) / (2 * M_PI) * w - 0.5;
  const double v = theta / M_PI * h - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const double tu = u - fu, tv = v - fv;
  const long i0 = ((static_cast<long>(fu) % w) + w) % w, i1 = (i0 + 1) % w;
  const long j0 = std::clamp(static_cast<long>(fv), 0L, static_cast<long>(h - 1));
  const long j1 = std::clamp(static_cast<long>(fv) + 1, 0L, static_cast<long>(h - 1));
  const auto& linear = linear_of_code();
  const uint8_t* a = image.at(static_cast<int>(i0), static_cast<int>(j0));
  const uint8_t* b = image.at(static_cast<int>(i1), static_cast<int>(j0));
  const uint8_t* c = image.at(static_cast<int>(i0), static_cast<int>(j1));
  const uint8_t* d = image.at(static_cast<int>(i1), static_cast<int>(j1));
  std::array<double, 3> out{};
  for (int k = 0; k < 3; ++k) {
    const double top = (1 - tu) * linear[a[k]] + tu * linear[b[k]];
    const double bottom = (1 - tu) * linear[c[k]] + tu * linear[d[k]];
    out[k] = linear_to_srgb((1 - tv) * top + tv * bottom);
  }
  return out;
}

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
  return shade_samples(mesh, hits, width, height, 1, shade);
}

RgbImage shade_samples(const PackedMesh& mesh, const std::vector<RayHit>& hits, int width,
                       int height, int samples, const ShadeSpec& shade) {
  if (samples < 1 || hits.size() != static_cast<size_t>(width) * height * samples)
    throw Error("shade_samples: " + std::to_string(hits.size()) + " hits for a " +
                std::to_string(width) + "x" + std::to_string(height) + " image of " +
                std::to_string(samples) + " samples a pixel");
  RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.assign(3 * static_cast<size_t>(width) * height, 0);
  const std::vector<Vec3> centres = boundary_centres(mesh);
  if (shade.kind == ShadeKind::kTexture) {
    if (shade.boundary_textures.empty()) require_texture(shade.texture);
    if (!shade.texture.pixels.empty() || shade.texture.width || shade.texture.height)
      require_texture(shade.texture);
    for (const auto& entry : shade.boundary_textures) require_texture(entry.second);
  }
  const SkyTurn sky_turn(shade.sky_yaw_pitch_roll_degrees);

  // Ranges for the normalised shades.
  Vec4 lower{INFINITY, INFINITY, INFINITY, INFINITY},
      upper{-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  // Without an embedding (a metric space) the position shade colours the chart point.
  auto position_of = [&](const RayHit& hit) {
    if (mesh.has_embedding()) return embedding_point(mesh, hit.base, hit.position);
    const Vec3 c = chart_point(mesh, hit.base, hit.position);
    return Vec4{c[0], c[1], c[2], 0.0};
  };
  for (const Vec4& p : mesh.embedding)
    for (int c = 0; c < 4; ++c) {
      lower[c] = std::min(lower[c], p[c]);
      upper[c] = std::max(upper[c], p[c]);
    }
  if (!mesh.has_embedding())
    for (const Vec3& p : mesh.chart)
      for (int c = 0; c < 3; ++c) {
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

  auto shade_one = [&](const RayHit& hit, uint8_t* px) {
    if (hit.status == RayStatus::kObject && shade.objects) {
      const std::array<uint8_t, 3> rgb = object_colour(mesh, *shade.objects, hit);
      std::copy(rgb.begin(), rgb.end(), px);
      return;
    }
    if (hit.status != RayStatus::kBoundary) {
      const uint8_t* c = hit.status == RayStatus::kMaxSteps  ? kMaxStepsColor
                         : hit.status == RayStatus::kOutside ? kBackgroundColor
                         : hit.status == RayStatus::kLength  ? kLengthColor
                                                             : kDegenerateColor;
      std::copy(c, c + 3, px);
      return;
    }
    const uint8_t* base_colour = palette(hit.boundary_id);
    switch (shade.kind) {
      case ShadeKind::kChecker:
        checker_colour(hit.boundary_id, chart_point(mesh, hit.base, hit.position),
                       centres[hit.boundary_id], px);
        break;
      case ShadeKind::kPosition: {
        // As in the dissertation: the colour encodes where in R^4 the ray ended.
        const Vec4 p = position_of(hit);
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
        const double t = max_crossings > 0 ? static_cast<double>(hit.crossings) / max_crossings : 0;
        put(px, t, 1 - std::abs(2 * t - 1), 1 - t);
        break;
      }
      case ShadeKind::kTexture: {
        const auto own = shade.boundary_textures.find(hit.boundary_id);
        const RgbImage* texture = own != shade.boundary_textures.end() ? &own->second
                                  : shade.texture.width > 0            ? &shade.texture
                                                                       : nullptr;
        const Vec3 p = chart_point(mesh, hit.base, hit.position);
        if (!texture) {
          checker_colour(hit.boundary_id, p, centres[hit.boundary_id], px);
          break;
        }
        // Equirectangular: longitude across, latitude down, seen from the boundary's centre.
        const Vec3& o = centres[hit.boundary_id];
        const Vec3 v = sky_turn.apply({p[0] - o[0], p[1] - o[1], p[2] - o[2]});
        const Angles a = angles_about(v, {0, 0, 0});
        const std::array<double, 3> rgb = sample_equirectangular(*texture, a.theta, a.phi);
        put(px, rgb[0], rgb[1], rgb[2]);
        break;
      }
    }
  };

  const size_t pixels = static_cast<size_t>(width) * height;
  if (samples == 1) {
    for (size_t n = 0; n < pixels; ++n) shade_one(hits[n], &image.pixels[3 * n]);
    return image;
  }
  const auto& linear = linear_of_code();
  for (size_t n = 0; n < pixels; ++n) {
    double sum[3] = {0, 0, 0};
    for (int s = 0; s < samples; ++s) {
      uint8_t rgb[3];
      shade_one(hits[n * samples + s], rgb);
      for (int c = 0; c < 3; ++c) sum[c] += linear[rgb[c]];
    }
    put(&image.pixels[3 * n], linear_to_srgb(sum[0] / samples), linear_to_srgb(sum[1] / samples),
        linear_to_srgb(sum[2] / samples));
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
