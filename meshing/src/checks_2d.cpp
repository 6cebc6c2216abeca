// Validity checks of 2D space-meshes, and the triangle adjacency the 2D walk needs.
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "openmesh_2d.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

using EdgeKey = std::pair<int32_t, int32_t>;  // (smaller vertex, larger vertex)

struct EdgeUse {
  int32_t triangle;
  int edge;
  bool forward;  // traversed from the smaller to the larger vertex
};

std::string edge_text(const EdgeKey& k) {
  return "edge (" + std::to_string(k.first) + ", " + std::to_string(k.second) + ")";
}

std::map<EdgeKey, std::vector<EdgeUse>> edge_uses(const SpaceMesh2D& m) {
  std::map<EdgeKey, std::vector<EdgeUse>> uses;
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int32_t a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}].push_back({static_cast<int32_t>(t), e, a < b});
    }
  return uses;
}

// OpenMesh prints to its own error stream when it refuses a face; the checks report that
// themselves, so the stream is quiet while the half-edge form is built.
class QuietOpenMesh {
 public:
  QuietOpenMesh() { omerr().disable(); }
  ~QuietOpenMesh() { omerr().enable(); }
};

}  // namespace

bool Check2DReport::passed() const {
  return std::all_of(items.begin(), items.end(), [](const Check2DItem& i) { return i.passed; });
}

std::string Check2DReport::summary() const {
  std::ostringstream s;
  for (const Check2DItem& i : items)
    s << (i.passed ? "  ok    " : "  FAIL  ") << i.name << (i.detail.empty() ? "" : ": ")
      << i.detail << "\n";
  s << (passed() ? "all checks passed" : "some checks FAILED") << " (" << boundary_loops
    << " boundary loop" << (boundary_loops == 1 ? "" : "s") << ")\n";
  return s.str();
}

Check2DReport check_space_mesh_2d(const SpaceMesh2D& m) {
  Check2DReport report;
  const auto add = [&report](const std::string& name, const std::string& failure) {
    report.items.push_back({name, failure.empty(), failure});
    return failure.empty();
  };

  // Indices first: every later check reads through them.
  std::string bad;
  const size_t nv = m.chart.size();
  if (m.embedding.size() != nv)
    bad = std::to_string(nv) + " chart points but " + std::to_string(m.embedding.size()) +
          " embedded points";
  else if (m.edge_boundary.size() != m.triangles.size())
    bad = std::to_string(m.triangles.size()) + " triangles but " +
          std::to_string(m.edge_boundary.size()) + " boundary-id triples";
  for (size_t t = 0; bad.empty() && t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    for (int32_t v : tri)
      if (v < 0 || static_cast<size_t>(v) >= nv)
        bad = "triangle " + std::to_string(t) + " names vertex " + std::to_string(v) + " of " +
              std::to_string(nv);
    if (bad.empty() && (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]))
      bad = "triangle " + std::to_string(t) + " repeats a vertex";
  }
  for (size_t v = 0; bad.empty() && v < nv; ++v)
    if (!std::isfinite(m.chart[v][0]) || !std::isfinite(m.chart[v][1]) ||
        !std::isfinite(m.embedding[v][0]) || !std::isfinite(m.embedding[v][1]) ||
        !std::isfinite(m.embedding[v][2]))
      bad = "vertex " + std::to_string(v) + " has a non-finite coordinate";
  for (int d = 0; bad.empty() && d < 2; ++d)
    if (!(m.period[d] >= 0) || !std::isfinite(m.period[d]))
      bad = "chart period " + std::to_string(d) + " is " + std::to_string(m.period[d]) +
            " (must be >= 0; 0: not periodic)";
  if (m.triangles.empty()) bad = "the mesh has no triangles";
  if (!add("indices", bad)) return report;

  const auto uses = edge_uses(m);
  std::string manifold, oriented, boundary_ids;
  for (const auto& [key, list] : uses) {
    if (list.size() > 2 && manifold.empty())
      manifold = edge_text(key) + " is in " + std::to_string(list.size()) +
                 " triangles (at most 2 on a surface)";
    if (list.size() == 2 && list[0].forward == list[1].forward && oriented.empty())
      oriented = "triangles " + std::to_string(list[0].triangle) + " and " +
                 std::to_string(list[1].triangle) + " traverse " + edge_text(key) +
                 " in the same sense: the surface is not consistently oriented (a flipped "
                 "triangle, or a non-orientable surface such as a Moebius strip)";
    for (const EdgeUse& u : list) {
      const int32_t id = m.edge_boundary[u.triangle][u.edge];
      const bool on_boundary = list.size() == 1;
      if (boundary_ids.empty() && on_boundary &&
          (id < 0 || static_cast<size_t>(id) >= m.boundary_names.size()))
        boundary_ids = "boundary " + edge_text(key) + " of triangle " + std::to_string(u.triangle) +
                       " has boundary id " + std::to_string(id) + " (the mesh names " +
                       std::to_string(m.boundary_names.size()) + " boundaries)";
      if (boundary_ids.empty() && !on_boundary && id >= 0)
        boundary_ids = "interior " + edge_text(key) + " of triangle " + std::to_string(u.triangle) +
                       " carries boundary id " + std::to_string(id);
    }
  }
  // Each vertex's link (the far edges of its triangles) must be one path or one cycle.
  if (manifold.empty()) {
    std::vector<std::vector<EdgeKey>> link(nv);
    for (const auto& tri : m.triangles)
      for (int e = 0; e < 3; ++e) {
        const int32_t a = tri[(e + 1) % 3], b = tri[(e + 2) % 3];
        link[tri[e]].push_back({std::min(a, b), std::max(a, b)});
      }
    for (size_t v = 0; manifold.empty() && v < nv; ++v) {
      if (link[v].empty()) {
        manifold = "vertex " + std::to_string(v) + " is in no triangle";
        break;
      }
      std::map<int32_t, std::vector<int32_t>> graph;
      for (const EdgeKey& k : link[v]) {
        graph[k.first].push_back(k.second);
        graph[k.second].push_back(k.first);
      }
      bool degree_ok = true;
      for (const auto& [node, next] : graph) degree_ok = degree_ok && next.size() <= 2;
      std::set<int32_t> seen{graph.begin()->first};
      std::vector<int32_t> stack{graph.begin()->first};
      while (!stack.empty()) {
        const int32_t n = stack.back();
        stack.pop_back();
        for (int32_t k : graph[n])
          if (seen.insert(k).second) stack.push_back(k);
      }
      if (!degree_ok || seen.size() != graph.size())
        manifold = "vertex " + std::to_string(v) +
                   " is non-manifold: its link is not one path or one cycle (two fans meet "
                   "there)";
    }
  }
  add("manifold", manifold);
  add("consistent_orientation", oriented);

  std::string chart_orientation, degenerate;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    // Across a periodic chart's seam the corners are a period apart; unwrapped, they lie together.
    const Vec2& a = m.chart[tri[0]];
    const Vec2 b = unwrap_chart_2d(m, m.chart[tri[1]], a),
               c = unwrap_chart_2d(m, m.chart[tri[2]], a);
    const double twice_area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (!(twice_area > 0) && chart_orientation.empty() && has_chart_2d(m)) {
      std::ostringstream s;
      s << "triangle " << t << " has chart area " << 0.5 * twice_area
        << " (must be > 0: counter-clockwise)";
      chart_orientation = s.str();
    }
    const Vec3 &p = m.embedding[tri[0]], &q = m.embedding[tri[1]], &r = m.embedding[tri[2]];
    const Vec3 u = sub(q, p), w = sub(r, p);
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double longest = std::max({dot(u, u), dot(w, w), dot(sub(r, q), sub(r, q))});
    // |n| = 2 area; relative to the longest edge squared it is twice the sine-like shape measure,
    // which no meshed triangle takes below 1e-10 unless it has collapsed.
    if (!(std::sqrt(dot(n, n)) > 1e-10 * longest) && degenerate.empty()) {
      std::ostringstream s;
      s << "triangle " << t << " is degenerate in R^3 (area " << 0.5 * std::sqrt(dot(n, n))
        << ", longest edge " << std::sqrt(longest) << ")";
      degenerate = s.str();
    }
  }
  // An imported surface has no chart to be oriented in; its orientation is the faces' own,
  // which consistent_orientation checks.
  if (has_chart_2d(m)) add("chart_orientation", chart_orientation);
  add("nondegenerate", degenerate);
  add("boundary_ids", boundary_ids);

  // Boundary loops, walked on OpenMesh's half-edges (only meaningful on a manifold).
  if (manifold.empty() && oriented.empty()) {
    QuietOpenMesh quiet;
    detail::OpenMesh2D held;
    detail::build_openmesh_2d(m, held);
    if (held.refused_triangle >= 0) {
      add("halfedge", "OpenMesh refused triangle " + std::to_string(held.refused_triangle));
    } else {
      std::set<int> visited;
      for (const auto h : held.mesh.halfedges()) {
        if (!held.mesh.is_boundary(h) || visited.count(h.idx())) continue;
        ++report.boundary_loops;
        auto k = h;
        do {
          visited.insert(k.idx());
          k = held.mesh.next_halfedge_handle(k);
        } while (k != h);
      }
    }
  }
  return report;
}

std::vector<std::array<int32_t, 3>> triangle_neighbours_2d(const SpaceMesh2D& m) {
  std::vector<std::array<int32_t, 3>> neighbours(m.triangles.size(), {-1, -1, -1});
  for (const auto& [key, list] : edge_uses(m)) {
    if (list.size() > 2 || (list.size() == 2 && list[0].forward == list[1].forward))
      throw Error(edge_text(key) + " is not an edge of a manifold, consistently oriented surface");
    if (list.size() == 2) {
      neighbours[list[0].triangle][list[0].edge] = list[1].triangle;
      neighbours[list[1].triangle][list[1].edge] = list[0].triangle;
    }
  }
  return neighbours;
}

}  // namespace spacemesh
