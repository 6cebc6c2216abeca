// The `surface` 2D space (issue 16): an imported triangle surface taken as the space itself. The
// faces are the cells; their R^3 edge lengths are the metric. There is no chart.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

SpaceMesh2D surface_space_2d(const TriangleSurface& surface) {
  const std::string& name = surface.source.empty() ? std::string("the surface") : surface.source;
  if (surface.faces.empty()) throw Error(name + ": the surface has no faces, so it is no 2D space");
  // Only the vertices the faces use: a stray vertex would be a point of no triangle.
  std::vector<int32_t> renumber(surface.vertices.size(), -1);
  SpaceMesh2D mesh;
  mesh.space = "surface";
  mesh.boundary_names = {"boundary"};
  for (size_t f = 0; f < surface.faces.size(); ++f) {
    const Tri& face = surface.faces[f];
    std::array<int32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const int32_t v = face[k];
      if (v < 0 || static_cast<size_t>(v) >= surface.vertices.size())
        throw Error(name + ": face " + std::to_string(f) + " names vertex " + std::to_string(v) +
                    " of " + std::to_string(surface.vertices.size()));
      for (double c : surface.vertices[v])
        if (!std::isfinite(c))
          throw Error(name + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
      if (renumber[v] < 0) {
        renumber[v] = static_cast<int32_t>(mesh.embedding.size());
        mesh.embedding.push_back(surface.vertices[v]);
      }
      tri[k] = renumber[v];
    }
    const Vec3 &p = mesh.embedding[tri[0]], &q = mesh.embedding[tri[1]],
               &r = mesh.embedding[tri[2]];
    const Vec3 u = sub(q, p), w = sub(r, p);
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double longest = std::max({dot(u, u), dot(w, w), dot(sub(r, q), sub(r, q))});
    const bool repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
    if (repeated || !(std::sqrt(dot(n, n)) > 1e-10 * longest)) {
      std::ostringstream s;
      s << name << ": face " << f << " is degenerate ("
        << (repeated ? std::string("it repeats a vertex")
                     : "area " + std::to_string(0.5 * std::sqrt(dot(n, n))) + ", longest edge " +
                           std::to_string(std::sqrt(longest)))
        << "): every triangle of a 2D space needs a positive area";
      throw Error(s.str());
    }
    mesh.max_edge = std::max(mesh.max_edge, std::sqrt(longest));
    mesh.triangles.push_back(tri);
  }
  mesh.chart.assign(mesh.embedding.size(), Vec2{0, 0});

  // Edges: at most two faces each, traversed once each way; an edge of one face is a border.
  std::map<std::pair<int32_t, int32_t>, std::vector<std::pair<int32_t, bool>>> uses;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int32_t a = mesh.triangles[t][e], b = mesh.triangles[t][(e + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}].push_back({static_cast<int32_t>(t), a < b});
    }
  for (const auto& [edge, list] : uses) {
    if (list.size() > 2)
      throw Error(name + ": the surface is non-manifold: faces " + std::to_string(list[0].first) +
                  ", " + std::to_string(list[1].first) + " and " + std::to_string(list[2].first) +
                  " share one edge (" + std::to_string(list.size()) +
                  " faces; a 2D space allows at most 2)");
    if (list.size() == 2 && list[0].second == list[1].second)
      throw Error(name + ": faces " + std::to_string(list[0].first) + " and " +
                  std::to_string(list[1].first) +
                  " traverse their shared edge in the same sense: the surface is not "
                  "consistently oriented (a flipped face, or a non-orientable surface such as a "
                  "Moebius strip)");
  }
  mesh.edge_boundary.assign(mesh.triangles.size(), {-1, -1, -1});
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int32_t a = mesh.triangles[t][e], b = mesh.triangles[t][(e + 1) % 3];
      if (uses.at({std::min(a, b), std::max(a, b)}).size() == 1) mesh.edge_boundary[t][e] = 0;
    }

  // The remaining checks (a vertex where two fans meet, above all) are the 2D checks'.
  const Check2DReport report = check_space_mesh_2d(mesh);
  for (const Check2DItem& item : report.items)
    if (!item.passed) {
      const bool dropped = mesh.embedding.size() != surface.vertices.size();
      throw Error(name + ": not a 2D space (" + item.name + "): " + item.detail +
                  (dropped ? " (vertex numbers count only the vertices the faces use)" : ""));
    }
  return mesh;
}

}  // namespace spacemesh
