// The mesh validity checks of `spacemesh check`.
#include "spacemesh/meshing/checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "cgal_adapter.h"
#include "face_key.h"

namespace spacemesh {

namespace {

struct Recorder {
  CheckResult& r;
  size_t max;
  void add(int64_t id) {
    if (r.first_offenders.size() < max) r.first_offenders.push_back(id);
    ++r.violations;
  }
};

CheckResult make(const char* name, const char* description, const char* kind) {
  CheckResult r;
  r.name = name;
  r.description = description;
  r.offender_kind = kind;
  return r;
}

CheckResult check_indices(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("tet_indices", "every tet names four distinct, existing vertices", "tet");
  Recorder rec{r, o.max_offenders};
  const auto n = static_cast<int64_t>(m.chart.size());
  if (m.embedding.size() != m.chart.size()) {
    r.note = "embedding has " + std::to_string(m.embedding.size()) + " points, chart has " +
             std::to_string(m.chart.size());
    ++r.violations;
  }
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& v = m.tets[t];
    bool bad = false;
    for (int k = 0; k < 4; ++k) {
      if (v[k] < 0 || v[k] >= n) bad = true;
      for (int l = 0; l < k; ++l) bad = bad || v[k] == v[l];
    }
    if (bad) rec.add(static_cast<int64_t>(t));
  }
  if (m.tets.empty()) {
    r.note = "the mesh has no tetrahedra";
    ++r.violations;
  }
  return r;
}

CheckResult check_finite(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("finite_coordinates", "every chart and R^4 coordinate is finite", "vertex");
  Recorder rec{r, o.max_offenders};
  for (size_t v = 0; v < m.chart.size(); ++v) {
    bool ok = std::all_of(m.chart[v].begin(), m.chart[v].end(),
                          [](double x) { return std::isfinite(x); });
    if (v < m.embedding.size())
      ok = ok && std::all_of(m.embedding[v].begin(), m.embedding[v].end(),
                             [](double x) { return std::isfinite(x); });
    if (!ok) rec.add(static_cast<int64_t>(v));
  }
  return r;
}

CheckResult check_orientation(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r =
      make("chart_orientation",
           "every tet is positively oriented in the chart (CGAL exact orientation)", "tet");
  Recorder rec{r, o.max_offenders};
  const std::vector<int8_t> signs = cgal::exact_tet_orientations(m.chart, m.tets);
  for (size_t t = 0; t < signs.size(); ++t)
    if (signs[t] != 1) rec.add(static_cast<int64_t>(t));
  return r;
}

// Adjacent tets must induce opposite orientations on their shared face: this holds for any
// orientable mesh, whether or not a global chart exists.
CheckResult check_face_consistency(const SpaceMesh& m, const std::vector<FaceSlot>& slots,
                                   const CheckOptions& o) {
  CheckResult r = make("orientation_consistency",
                       "adjacent tets induce opposite orientations on their shared face", "tet");
  Recorder rec{r, o.max_offenders};
  auto oriented = [&](const FaceSlot& s) {
    const Tet& v = m.tets[s.tet];
    return Tri{v[kTetFaceVertices[s.face][0]], v[kTetFaceVertices[s.face][1]],
               v[kTetFaceVertices[s.face][2]]};
  };
  auto even_rotation = [](const Tri& a, const Tri& b) {  // b is a cyclic shift of a
    for (int s = 0; s < 3; ++s)
      if (a[0] == b[s] && a[1] == b[(s + 1) % 3] && a[2] == b[(s + 2) % 3]) return true;
    return false;
  };
  for (size_t i = 0; i + 1 < slots.size(); ++i) {
    if (!(slots[i].key == slots[i + 1].key)) continue;
    if (i + 2 < slots.size() && slots[i + 2].key == slots[i].key) continue;  // non-manifold
    if (i > 0 && slots[i - 1].key == slots[i].key) continue;
    if (even_rotation(oriented(slots[i]), oriented(slots[i + 1]))) rec.add(slots[i].tet);
  }
  return r;
}

CheckResult check_embedding_volume(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("embedding_nondegenerate",
                       "every tet's R^4 volume is above a threshold relative to its edges", "tet");
  Recorder rec{r, o.max_offenders};
  double worst = INFINITY;
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& v = m.tets[t];
    double sum_sq = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        for (int c = 0; c < 4; ++c) {
          const double d = m.embedding[v[a]][c] - m.embedding[v[b]][c];
          sum_sq += d * d;
        }
    const double rms = std::sqrt(sum_sq / 6.0);
    const double relative = rms > 0 ? embedding_volume(m, static_cast<int32_t>(t)) * 6.0 *
                                          std::sqrt(2.0) / (rms * rms * rms)
                                    : 0.0;
    worst = std::min(worst, relative);
    if (!(relative > o.min_relative_volume)) rec.add(static_cast<int64_t>(t));
  }
  std::ostringstream note;
  note << "threshold " << o.min_relative_volume << " (regular tet = 1); smallest " << worst;
  r.note = note.str();
  return r;
}

CheckResult check_face_manifold(const std::vector<FaceSlot>& slots, const CheckOptions& o) {
  CheckResult r = make("face_manifold", "each triangle belongs to at most two tets", "tet");
  Recorder rec{r, o.max_offenders};
  for (size_t i = 0; i < slots.size();) {
    size_t j = i + 1;
    while (j < slots.size() && slots[j].key == slots[i].key) ++j;
    if (j - i > 2) rec.add(slots[i].tet);
    i = j;
  }
  return r;
}

CheckResult check_boundary(const SpaceMesh& m, const std::vector<FaceSlot>& slots,
                           const CheckOptions& o) {
  CheckResult r = make("boundary",
                       "boundary triangles form closed, consistently oriented 2-manifolds, each "
                       "tagged with its boundary",
                       "face");
  Recorder rec{r, o.max_offenders};
  // The faces used by exactly one tet, oriented outward.
  std::unordered_map<FaceKey, Tri, FaceKeyHash> open_faces;
  for (size_t i = 0; i < slots.size();) {
    size_t j = i + 1;
    while (j < slots.size() && slots[j].key == slots[i].key) ++j;
    if (j - i == 1) {
      const Tet& v = m.tets[slots[i].tet];
      const int f = slots[i].face;
      open_faces[slots[i].key] = {v[kTetFaceVertices[f][0]], v[kTetFaceVertices[f][1]],
                                  v[kTetFaceVertices[f][2]]};
    }
    i = j;
  }
  std::vector<std::string> problems;
  // Every open face is tagged exactly once, with a valid id.
  std::unordered_map<FaceKey, size_t, FaceKeyHash> tagged;
  std::map<int32_t, std::vector<Tri>> faces_by_id;
  for (size_t f = 0; f < m.boundary_faces.size(); ++f) {
    const BoundaryFace& bf = m.boundary_faces[f];
    const FaceKey key = make_face_key(bf.vertices[0], bf.vertices[1], bf.vertices[2]);
    const bool valid_id =
        bf.boundary_id >= 0 && static_cast<size_t>(bf.boundary_id) < m.boundary_names.size();
    if (!open_faces.count(key) || tagged.count(key) || !valid_id) {
      rec.add(static_cast<int64_t>(f));
      continue;
    }
    tagged[key] = f;
    faces_by_id[bf.boundary_id].push_back(open_faces[key]);
  }
  size_t untagged = 0;
  for (const auto& kv : open_faces)
    if (!tagged.count(kv.first)) ++untagged;
  if (untagged) {
    r.violations += untagged;
    problems.push_back(std::to_string(untagged) + " boundary triangles carry no boundary tag");
  }
  // Each tagged boundary is closed and consistently oriented: every directed edge is matched
  // by exactly one reversed edge within the same boundary.
  for (const auto& [id, tris] : faces_by_id) {
    std::map<std::pair<int32_t, int32_t>, int> directed;
    for (const Tri& t : tris)
      for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    size_t bad_edges = 0;
    for (const auto& [e, count] : directed) {
      auto rev = directed.find({e.second, e.first});
      if (count != 1 || rev == directed.end() || rev->second != 1) ++bad_edges;
    }
    const bool cgal_ok = cgal::is_closed_oriented_surface(m.chart, tris);
    if (bad_edges || !cgal_ok) {
      r.violations += std::max<size_t>(bad_edges, 1);
      problems.push_back("boundary '" + m.boundary_names[id] + "' is not a closed, oriented " +
                         "2-manifold (" + std::to_string(bad_edges) + " unmatched edges)");
    }
  }
  for (size_t i = 0; i < problems.size(); ++i) r.note += (i ? "; " : "") + problems[i];
  return r;
}

// The link of an interior vertex must be a sphere (closed, connected, Euler characteristic 2)
// and that of a boundary vertex a disc (connected, with border, Euler characteristic 1).
CheckResult check_vertex_links(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("vertex_manifold",
                       "the link of every interior vertex is a sphere, of every boundary vertex a "
                       "disc",
                       "vertex");
  Recorder rec{r, o.max_offenders};
  const size_t nv = m.chart.size();
  std::vector<int32_t> start(nv + 1, 0);
  for (const Tet& t : m.tets)
    for (int32_t v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int32_t> incident(start.back());
  std::vector<int32_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int32_t v : m.tets[t]) incident[fill[v]++] = static_cast<int32_t>(t);

  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<int32_t> verts, parent;
  std::vector<std::array<int32_t, 3>> tris;
  for (size_t v = 0; v < nv; ++v) {
    const int32_t begin = start[v], end = start[v + 1];
    if (begin == end) {  // a vertex no tet uses
      rec.add(static_cast<int64_t>(v));
      continue;
    }
    tris.clear();
    for (int32_t i = begin; i < end; ++i) {
      const Tet& t = m.tets[incident[i]];
      int local = 0;
      while (t[local] != static_cast<int32_t>(v)) ++local;
      tris.push_back({t[kTetFaceVertices[local][0]], t[kTetFaceVertices[local][1]],
                      t[kTetFaceVertices[local][2]]});
    }
    edges.clear();
    verts.clear();
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) {
        edges.push_back(std::minmax(t[k], t[(k + 1) % 3]));
        verts.push_back(t[k]);
      }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    // Union-find over link vertices joined by link edges: connectedness of the link.
    parent.resize(verts.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto index = [&](int32_t x) {
      return static_cast<int32_t>(std::lower_bound(verts.begin(), verts.end(), x) - verts.begin());
    };
    auto find = [&](int32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const auto& e : edges) parent[find(index(e.first))] = find(index(e.second));
    std::sort(edges.begin(), edges.end());
    size_t distinct = 0, border = 0;
    bool over_used = false;
    for (size_t i = 0; i < edges.size();) {
      size_t j = i + 1;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      ++distinct;
      if (j - i == 1) ++border;
      if (j - i > 2) over_used = true;
      i = j;
    }
    size_t components = 0;
    for (size_t i = 0; i < verts.size(); ++i)
      if (find(static_cast<int32_t>(i)) == static_cast<int32_t>(i)) ++components;
    const long euler = static_cast<long>(verts.size()) - static_cast<long>(distinct) +
                       static_cast<long>(tris.size());
    const bool sphere = border == 0 && euler == 2;
    const bool disc = border > 0 && euler == 1;
    if (over_used || components != 1 || !(sphere || disc)) rec.add(static_cast<int64_t>(v));
  }
  return r;
}

// For meshes built from prisms: every quad shared by two prisms is split by the same diagonal on
// both sides, and each prism's tets use exactly one diagonal per quad.
CheckResult check_prism_splits(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r =
      make("prism_splits",
           "every quad shared by two prisms is split by the same diagonal on both sides", "prism");
  Recorder rec{r, o.max_offenders};
  const PrismRecord& pr = m.prisms;
  if (pr.prism_vertices.empty()) {
    r.applicable = false;
    r.note = "not built from prisms";
    return r;
  }
  if (pr.tet_prism.size() != m.tets.size()) {
    r.note = "tet_prism has " + std::to_string(pr.tet_prism.size()) + " entries for " +
             std::to_string(m.tets.size()) + " tets";
    ++r.violations;
    return r;
  }
  std::vector<std::vector<int32_t>> tets_of(pr.prism_vertices.size());
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const int32_t p = pr.tet_prism[t];
    if (p == -1) continue;  // a tet not made from a prism (e.g. a welded apex)
    if (p < 0 || static_cast<size_t>(p) >= tets_of.size()) {
      rec.add(-1);
      continue;
    }
    tets_of[p].push_back(static_cast<int32_t>(t));
  }
  auto has_edge = [&](int32_t p, int32_t a, int32_t b) {
    for (int32_t t : tets_of[p]) {
      const Tet& v = m.tets[t];
      if (std::count(v.begin(), v.end(), a) && std::count(v.begin(), v.end(), b)) return true;
    }
    return false;
  };
  // quad (sorted corners) -> (prism, diagonal) of the first prism seen
  std::map<std::array<int32_t, 4>, std::pair<int32_t, std::pair<int32_t, int32_t>>> seen;
  for (size_t p = 0; p < pr.prism_vertices.size(); ++p) {
    const auto& v = pr.prism_vertices[p];
    bool bad = tets_of[p].size() != 3;
    for (int q = 0; q < 3 && !bad; ++q) {
      const int32_t a = v[q], b = v[(q + 1) % 3], a2 = v[q + 3], b2 = v[(q + 1) % 3 + 3];
      const bool d1 = has_edge(static_cast<int32_t>(p), a, b2);
      const bool d2 = has_edge(static_cast<int32_t>(p), b, a2);
      if (d1 == d2) {
        bad = true;
        break;
      }
      const std::pair<int32_t, int32_t> diagonal = d1 ? std::minmax(a, b2) : std::minmax(b, a2);
      std::array<int32_t, 4> key{a, b, a2, b2};
      std::sort(key.begin(), key.end());
      auto it = seen.find(key);
      if (it == seen.end()) {
        seen.emplace(key, std::make_pair(static_cast<int32_t>(p), diagonal));
      } else if (it->second.second != diagonal) {
        bad = true;
      }
    }
    if (bad) rec.add(static_cast<int64_t>(p));
  }
  return r;
}

}  // namespace

bool CheckReport::passed() const {
  return std::all_of(results.begin(), results.end(),
                     [](const CheckResult& r) { return r.passed(); });
}

std::string CheckReport::summary() const {
  std::ostringstream s;
  for (const CheckResult& r : results) {
    s << (r.applicable ? (r.passed() ? "  ok    " : "  FAIL  ") : "  n/a   ") << r.name;
    if (r.violations) {
      s << ": " << r.violations << " violation" << (r.violations == 1 ? "" : "s");
      if (!r.first_offenders.empty()) {
        s << "; first " << r.offender_kind << "s:";
        for (int64_t id : r.first_offenders) s << " " << id;
      }
    }
    if (!r.note.empty()) s << " (" << r.note << ")";
    s << "\n";
  }
  return s.str();
}

CheckReport check_mesh(const SpaceMesh& mesh, const CheckOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckReport report;
  report.results.push_back(check_indices(mesh, options));
  report.results.push_back(check_finite(mesh, options));
  if (report.results[0].passed()) {
    const std::vector<FaceSlot> slots = sorted_face_slots(mesh.tets);
    report.results.push_back(check_orientation(mesh, options));
    report.results.push_back(check_face_consistency(mesh, slots, options));
    report.results.push_back(check_embedding_volume(mesh, options));
    report.results.push_back(check_face_manifold(slots, options));
    report.results.push_back(check_boundary(mesh, slots, options));
    report.results.push_back(check_vertex_links(mesh, options));
    report.results.push_back(check_prism_splits(mesh, options));
  } else {
    CheckResult skipped;
    skipped.name = "remaining_checks";
    skipped.description = "skipped: tets name missing or repeated vertices";
    skipped.applicable = false;
    report.results.push_back(skipped);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace spacemesh
