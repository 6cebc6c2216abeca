// Closed, outward-oriented triangle surfaces used as chart boundaries.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "spacemesh/meshing/surface.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

namespace {

// p moved radially onto the sphere of `radius` about the origin.
Vec3 on_sphere(const Vec3& p, double radius) {
  const double n = norm(p);
  return {p[0] / n * radius, p[1] / n * radius, p[2] / n * radius};
}

}  // namespace

TriangleSurface make_icosphere(double radius, int subdivisions) {
  if (!(radius > 0)) throw Error("icosphere radius must be > 0, got " + std::to_string(radius));
  if (subdivisions < 0 || subdivisions > 8)
    throw Error("icosphere subdivisions must be in [0, 8], got " + std::to_string(subdivisions));
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSurface s;
  s.source =
      "icosphere(r=" + std::to_string(radius) + ", level=" + std::to_string(subdivisions) + ")";
  const Vec3 base[12] = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (const Vec3& p : base) s.vertices.push_back(on_sphere(p, radius));
  s.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int32_t, int32_t>, int32_t> midpoint;
    auto mid = [&](int32_t a, int32_t b) {
      const std::pair<int32_t, int32_t> key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const Vec3& p = s.vertices[a];
      const Vec3& q = s.vertices[b];
      s.vertices.push_back(
          on_sphere({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2}, radius));
      const int32_t id = static_cast<int32_t>(s.vertices.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Tri> finer;
    finer.reserve(s.faces.size() * 4);
    for (const Tri& f : s.faces) {
      const int32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    s.faces = std::move(finer);
  }
  return s;
}

TriangleSurface make_box_surface(const Vec3& lo, const Vec3& hi, int cells_per_side) {
  for (int c = 0; c < 3; ++c)
    if (!(hi[c] > lo[c])) throw Error("box must have min < max along every axis");
  if (cells_per_side < 1) throw Error("box cells per side must be >= 1");
  TriangleSurface s;
  s.source = "box";
  const int n = cells_per_side;
  std::map<std::array<int, 3>, int32_t> index;  // lattice point -> vertex id, shared by sides
  auto vertex = [&](std::array<int, 3> ijk) {
    auto it = index.find(ijk);
    if (it != index.end()) return it->second;
    Vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = lo[c] + (hi[c] - lo[c]) * ijk[c] / n;
    s.vertices.push_back(p);
    const int32_t id = static_cast<int32_t>(s.vertices.size() - 1);
    index.emplace(ijk, id);
    return id;
  };
  // Each side: fixed axis `axis` at lattice value 0 or n; (u, v) span the other two axes in the
  // order that makes u x v point outward.
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      int u = (axis + 1) % 3, v = (axis + 2) % 3;
      if (side == 0) std::swap(u, v);  // outward is -axis
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto at = [&](int da, int db) {
            std::array<int, 3> ijk{};
            ijk[axis] = side * n;
            ijk[u] = a + da;
            ijk[v] = b + db;
            return vertex(ijk);
          };
          const int32_t p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          s.faces.push_back({p00, p10, p11});
          s.faces.push_back({p00, p11, p01});
        }
    }
  }
  return s;
}

}  // namespace spacemesh
