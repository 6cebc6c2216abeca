// Generated (TetGen) black hole and wormhole meshes shared by several tests, built once per
// test executable, and seeded random rays inside them.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::test {

inline PackedMesh generate_packed(const std::string& space, double max_edge) {
  SpaceSpec spec;
  spec.space = space;
  spec.resolution.max_edge = max_edge;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  return pack_bases(generate_space(spec, options).mesh);
}

// Black hole rs = 1, chart shell 1 <= |p| <= 10.
inline const PackedMesh& blackhole_mesh() {
  static const PackedMesh mesh = generate_packed("blackhole", 1.3);
  return mesh;
}

// Wormhole rs = 1, mouths at areal radius 10; chart shell rho_b <= |p| <= rho_a.
inline const PackedMesh& wormhole_mesh() {
  static const PackedMesh mesh = generate_packed("wormhole", 3.0);
  return mesh;
}

inline Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Vec3 v{normal(rng), normal(rng), normal(rng)};
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// `count` rays from random chart points with radius in [r_min, r_max], random directions.
inline std::vector<RayStart> seeded_rays(const PackedMesh& mesh, size_t count, double r_min,
                                         double r_max, unsigned seed) {
  const PointLocator locator(mesh);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(r_min, r_max);
  std::vector<RayStart> rays;
  while (rays.size() < count) {
    const Vec3 u = random_unit(rng);
    const double r = radius(rng);
    const auto ray = chart_ray(mesh, locator, {u[0] * r, u[1] * r, u[2] * r}, random_unit(rng));
    if (ray) rays.push_back(*ray);  // points between the sphere and its polyhedron are skipped
  }
  return rays;
}

// A flat unit box glued along `axes` ("xyz": the 3-torus, every face glued; "x": a slab).
inline PackedMesh periodic_packed(const std::string& axes) {
  SpaceSpec spec;
  spec.space = "flat";
  spec.domain = "box:0,0,0,1,1,1";
  spec.periodic = axes;
  spec.resolution.max_edge = 0.5;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  return pack_bases(generate_space(spec, options).mesh);
}

// Seeded rays from random points of the unit box (in from its faces), each with max_length.
inline std::vector<RayStart> box_rays(const PackedMesh& mesh, size_t count, double max_length,
                                      unsigned seed) {
  const PointLocator locator(mesh);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(0.05, 0.95);
  std::vector<RayStart> rays;
  while (rays.size() < count) {
    const Vec3 p{coordinate(rng), coordinate(rng), coordinate(rng)};
    if (auto ray = chart_ray(mesh, locator, p, random_unit(rng))) {
      ray->max_length = max_length;
      rays.push_back(*ray);
    }
  }
  return rays;
}

}  // namespace spacemesh::test
