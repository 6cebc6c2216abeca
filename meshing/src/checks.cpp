// The mesh validity checks of `spacemesh check`.
//
// Speed: one pass over the tets feeds the orientation and R^4 volume checks, and one pass over
// the vertex stars (the tets around each vertex) feeds both the face checks and the vertex-link
// check, without sorting all 4n face slots. Both passes run on a few threads over blocks of ids
// whose results are merged in block order, so the report never depends on the thread count.
#include "spacemesh/meshing/checks.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "builtin_spaces.h"
#include "cgal_adapter.h"
#include "face_key.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/periodic.h"
#include "spacemesh/meshing/smooth_data.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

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

// Marks a check as not applying to this mesh, the note saying why.
CheckResult& not_applicable(CheckResult& r, std::string why) {
  r.applicable = false;
  r.note = std::move(why);
  return r;
}

// Records one violation by the mesh as a whole (not by one of its items), the note saying what.
CheckResult& violated(CheckResult& r, std::string what) {
  r.note = std::move(what);
  ++r.violations;
  return r;
}

// Sets the note to the parts one after another, as a default std::ostream writes them.
template <typename... Parts>
void set_note(CheckResult& r, const Parts&... parts) {
  std::ostringstream note;
  (note << ... << parts);
  r.note = note.str();
}

// Splits [0, n) into blocks of `block_size` items and runs them on up to one thread per core
// (util's parallel_for starts the threads): make_worker() gives each thread its callable
// worker(block, begin, end), with whatever scratch it keeps, and the threads take the next block
// as they finish one, so a thread slowed down by other jobs on the machine simply takes fewer.
// Callers keep one result per block and merge them in block order, so the outcome does not
// depend on the scheduling. Small inputs stay on the calling thread, where starting threads
// would cost more than it saves.
size_t block_count(size_t n, size_t block_size) {
  return (n + block_size - 1) / block_size;
}

template <typename MakeWorker>
void parallel_blocks(size_t n, size_t block_size, const MakeWorker& make_worker) {
  constexpr size_t kMinItemsPerThread = 8192;
  const size_t blocks = block_count(n, block_size);
  const size_t hardware = std::max(1u, std::thread::hardware_concurrency());
  const size_t threads =
      std::clamp<size_t>(n / kMinItemsPerThread, 1, std::min<size_t>({hardware, blocks, 8}));
  std::atomic<size_t> next{0};
  parallel_for(
      threads,
      [&](size_t) {
        auto worker = make_worker();
        for (size_t b; (b = next++) < blocks;)
          worker(b, b * block_size, std::min(n, (b + 1) * block_size));
      },
      static_cast<unsigned>(threads), /*min_per_thread=*/1);
}

// Runs body(begin, end) over [0, n) in parallel, for loops whose items write disjoint outputs
// (ranges, where parallel_for hands out single items).
template <typename Body>
void parallel_ranges(size_t n, const Body& body) {
  parallel_blocks(n, 4096,
                  [&] { return [&](size_t, size_t begin, size_t end) { body(begin, end); }; });
}

// A directed or undirected vertex pair as one sortable integer.
uint64_t pack_pair(int32_t a, int32_t b) {
  return static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32 | static_cast<uint32_t>(b);
}

// Offenders found in one range of ids: merged in range order, they are what one sequential pass
// would have recorded.
struct Offenders {
  size_t count = 0;
  std::vector<int64_t> first;
  void add(int64_t id, size_t max) {
    if (first.size() < max) first.push_back(id);
    ++count;
  }
  void merge_into(Recorder& rec) const {
    for (int64_t id : first)
      if (rec.r.first_offenders.size() < rec.max) rec.r.first_offenders.push_back(id);
    rec.r.violations += count;
  }
};

// Vertex -> the tets around it, in tet order (CSR).
struct Stars {
  std::vector<int32_t> start, tets;
  size_t count(size_t v) const { return static_cast<size_t>(start[v + 1] - start[v]); }
  const int32_t* of(size_t v) const { return tets.data() + start[v]; }
};

Stars vertex_stars(const SpaceMesh& m) {
  Stars s;
  s.start.assign(m.chart.size() + 1, 0);
  for (const Tet& t : m.tets)
    for (int32_t v : t) ++s.start[v + 1];
  std::partial_sum(s.start.begin(), s.start.end(), s.start.begin());
  s.tets.resize(s.start.back());
  std::vector<int32_t> fill(s.start.begin(), s.start.end() - 1);
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int32_t v : m.tets[t]) s.tets[fill[v]++] = static_cast<int32_t>(t);
  return s;
}

struct OpenFace {
  FaceKey key;
  Tri oriented;  // outward
};

// What the face checks need from the faces whose smallest vertex lies in one range, in key order:
// the triangles in more than two tets (by their first tet), the shared faces whose two tets
// induce the same orientation on them (by the first tet) and the faces of one tet only.
struct FaceScan {
  Offenders non_manifold, inconsistent;
  std::vector<OpenFace> open;
};

// The star of a vertex a holds everything the face and link checks need about it. Tet t around a
// with opposite face (x, y, z) (outward) has the outward faces (a, y, x), (a, z, y), (a, x, z):
// the face through a and link edge x -> y is (a, y, x). So a face's tets are the uses of its link
// edge, and two of them orient the face oppositely exactly when they run the edge oppositely.
// Each face is handled in the star of its smallest vertex; walking the vertices in order and each
// star's faces sorted by (middle, largest vertex, tet) gives the faces in key order, as a global
// sort of all 4n face slots would, for the cost of sorting a few dozen per vertex.
class StarScanner {
 public:
  explicit StarScanner(size_t vertex_count) : local_(vertex_count, -1) {}

  // Adds the faces whose smallest vertex is a to `faces`; returns whether the link of a is a
  // sphere or a disc.
  bool scan(const SpaceMesh& m, int32_t a, const int32_t* star, size_t count, FaceScan& faces,
            size_t max_offenders) {
    verts_.clear();
    edges_.clear();
    own_faces_.clear();
    // Gather the tets first: a tight loop of independent loads overlaps their cache misses,
    // which dominate otherwise (a tet is met once from each of its four scattered vertices).
    tets_.resize(count);
    for (size_t i = 0; i < count; ++i) tets_[i] = m.tets[star[i]];
    for (size_t i = 0; i < count; ++i) {
      const Tet& t = tets_[i];
      int own = 0;
      while (t[own] != a) ++own;
      const Tri tri{t[kTetFaceVertices[own][0]], t[kTetFaceVertices[own][1]],
                    t[kTetFaceVertices[own][2]]};
      int32_t corner[3];
      for (int k = 0; k < 3; ++k) {
        const int32_t x = tri[k];
        if (local_[x] < 0) {
          local_[x] = static_cast<int32_t>(verts_.size());
          verts_.push_back(x);
        }
        corner[k] = local_[x];
      }
      for (int k = 0; k < 3; ++k) {
        const auto [lo, hi] = std::minmax(corner[k], corner[(k + 1) % 3]);
        edges_.push_back({lo, hi});
        const int32_t x = tri[k], y = tri[(k + 1) % 3];
        if (x > a && y > a)
          own_faces_.push_back({x < y ? pack_pair(x, y) : pack_pair(y, x), star[i], x < y});
      }
    }
    for (int32_t x : verts_) local_[x] = -1;  // leave `local_` all -1 for the next vertex
    scan_own_faces(a, faces, max_offenders);
    return link_is_manifold(count);
  }

 private:
  struct FaceUse {
    uint64_t rest;  // (middle, largest) vertex
    int32_t tet;
    bool forward;  // the tet runs the link edge from the middle to the largest vertex
  };

  void scan_own_faces(int32_t a, FaceScan& faces, size_t max_offenders) {
    // A tet has each face once, so (vertices, tet) orders the uses totally.
    std::sort(own_faces_.begin(), own_faces_.end(), [](const FaceUse& p, const FaceUse& q) {
      return p.rest != q.rest ? p.rest < q.rest : p.tet < q.tet;
    });
    for (size_t i = 0; i < own_faces_.size();) {
      size_t j = i + 1;
      while (j < own_faces_.size() && own_faces_[j].rest == own_faces_[i].rest) ++j;
      const FaceUse& f = own_faces_[i];
      const auto b = static_cast<int32_t>(f.rest >> 32);
      const auto c = static_cast<int32_t>(f.rest & 0xFFFFFFFFu);
      if (j - i == 1)  // link edge b -> c gives the face (a, c, b)
        faces.open.push_back({FaceKey{a, b, c}, f.forward ? Tri{a, c, b} : Tri{a, b, c}});
      else if (j - i == 2 && own_faces_[i + 1].forward == f.forward)
        faces.inconsistent.add(f.tet, max_offenders);
      else if (j - i > 2)
        faces.non_manifold.add(f.tet, max_offenders);
      i = j;
    }
  }

  // How often each link edge is used: once on the border, twice inside, never more.
  struct EdgeUse {
    size_t distinct = 0, border = 0;
    bool over_used = false, connected = false;
  };

  // The link of an interior vertex must be a sphere (closed, connected, Euler characteristic 2)
  // and that of a boundary vertex a disc (connected, with border, Euler characteristic 1).
  bool link_is_manifold(size_t triangles) const {
    const EdgeUse use = verts_.size() <= kSmall ? small_link_use() : large_link_use();
    const long euler = static_cast<long>(verts_.size()) - static_cast<long>(use.distinct) +
                       static_cast<long>(triangles);
    const bool sphere = use.border == 0 && euler == 2;
    const bool disc = use.border > 0 && euler == 1;
    return !use.over_used && use.connected && (sphere || disc);
  }

  // Typical links have a few dozen vertices: with one bit per link vertex, edge uses are counted
  // in bit planes and connectedness found by flooding the adjacency masks.
  EdgeUse small_link_use() const {
    const size_t n = verts_.size();
    uint64_t once[kSmall], twice[kSmall], adjacent[kSmall];
    std::fill_n(once, n, 0);
    std::fill_n(twice, n, 0);
    std::fill_n(adjacent, n, 0);
    EdgeUse use;
    for (const auto& [p, q] : edges_) {  // p < q
      const uint64_t bit = uint64_t{1} << q;
      if (twice[p] & bit)
        use.over_used = true;
      else if (once[p] & bit)
        twice[p] |= bit;
      else
        once[p] |= bit;
      adjacent[p] |= bit;
      adjacent[q] |= uint64_t{1} << p;
    }
    for (size_t p = 0; p < n; ++p) {
      use.distinct += static_cast<size_t>(__builtin_popcountll(once[p]));
      use.border += static_cast<size_t>(__builtin_popcountll(once[p] & ~twice[p]));
    }
    uint64_t reached = 1, frontier = 1;
    while (frontier) {
      uint64_t next = 0;
      for (uint64_t f = frontier; f; f &= f - 1) next |= adjacent[__builtin_ctzll(f)];
      frontier = next & ~reached;
      reached |= frontier;
    }
    use.connected = reached == (n == kSmall ? ~uint64_t{0} : (uint64_t{1} << n) - 1);
    return use;
  }

  // Any link: union-find for connectedness, sorted edges for their uses.
  EdgeUse large_link_use() const {
    std::vector<int32_t> parent(verts_.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    size_t components = verts_.size();
    for (const auto& [p, q] : edges_) {
      const int32_t rp = find(p), rq = find(q);
      if (rp != rq) {
        parent[rp] = rq;
        --components;
      }
    }
    std::vector<std::pair<int32_t, int32_t>> edges = edges_;
    std::sort(edges.begin(), edges.end());
    EdgeUse use;
    use.connected = components == 1;
    for (size_t i = 0; i < edges.size();) {
      size_t j = i + 1;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      ++use.distinct;
      use.border += j - i == 1;
      use.over_used = use.over_used || j - i > 2;
      i = j;
    }
    return use;
  }

  static constexpr size_t kSmall = 64;  // link vertices that fit the bits of a uint64_t
  std::vector<int32_t> local_;          // mesh vertex -> link vertex; -1 between calls
  std::vector<int32_t> verts_;
  std::vector<std::pair<int32_t, int32_t>> edges_;  // (smaller, larger) link vertex
  std::vector<FaceUse> own_faces_;
  std::vector<Tet> tets_;
};

struct VertexScan {
  std::vector<FaceScan> faces;  // one per block of vertices, in order
  std::vector<uint8_t> manifold_link;
};

VertexScan scan_vertices(const SpaceMesh& m, size_t max_offenders) {
  constexpr size_t kBlock = 1024;
  const Stars stars = vertex_stars(m);
  const size_t nv = m.chart.size();
  VertexScan scan;
  scan.faces.resize(block_count(nv, kBlock));
  scan.manifold_link.resize(nv);
  parallel_blocks(nv, kBlock, [&] {
    return [&, scanner = StarScanner(nv)](size_t block, size_t begin, size_t end) mutable {
      FaceScan faces;  // filled locally: blocks' results share cache lines in `scan.faces`
      for (size_t v = begin; v < end; ++v)  // a vertex no tet uses fails too
        scan.manifold_link[v] =
            stars.count(v) > 0 && scanner.scan(m, static_cast<int32_t>(v), stars.of(v),
                                               stars.count(v), faces, max_offenders);
      scan.faces[block] = std::move(faces);
    };
  });
  return scan;
}

CheckResult check_indices(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("tet_indices", "every tet names four distinct, existing vertices", "tet");
  Recorder rec{r, o.max_offenders};
  const auto n = static_cast<int64_t>(m.chart.size());
  if (m.has_edge_lengths() && m.edge_lengths.size() != m.tets.size()) {
    violated(r, std::to_string(m.edge_lengths.size()) + " edge-length records for " +
                    std::to_string(m.tets.size()) + " tets");
  } else if ((m.has_embedding() || !m.has_edge_lengths()) && m.embedding.size() != m.chart.size()) {
    violated(r, "embedding has " + std::to_string(m.embedding.size()) + " points, chart has " +
                    std::to_string(m.chart.size()));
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
  if (m.tets.empty()) violated(r, "the mesh has no tetrahedra");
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

// The tolerance of the embedding checks, relative to 1 + |X|: far above the rounding of one
// evaluation of the map, far below any edit that changes a coordinate's digits.
constexpr double kEmbeddingTolerance = 1e-9;

bool close(double a, double b) {
  return std::abs(a - b) <= kEmbeddingTolerance * (1 + std::abs(b));
}

CheckResult check_w_array(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r =
      make("w_array", "the file's w point array equals the embedding's w (within 1e-9)", "vertex");
  if (m.stored_w.empty()) return not_applicable(r, "no w array");
  if (m.stored_w.size() != m.embedding.size())
    return violated(r, "w has " + std::to_string(m.stored_w.size()) + " values for " +
                           std::to_string(m.embedding.size()) + " points");
  Recorder rec{r, o.max_offenders};
  for (size_t v = 0; v < m.embedding.size(); ++v)
    if (!close(m.stored_w[v], m.embedding[v][3])) rec.add(static_cast<int64_t>(v));
  return r;
}

// For the checks against the stored space: resolve(spec) takes what the check needs (`needed`,
// e.g. "a metric") from the mesh's stored spec. Returns false, with r marked, where it cannot:
// not applicable for an extrusion recipe (built by modelling steps, it has no closed form), one
// violation where the spec does not parse or resolve() throws.
template <typename Resolve>
bool resolve_stored_spec(const SpaceMesh& m, CheckResult& r, const char* needed,
                         const Resolve& resolve) {
  try {
    const SpaceSpec spec = parse_spec_text(m.metadata.spec_toml, "the stored spec");
    if (space_info(spec.space).extrusion_recipe) {
      not_applicable(r, spec.space + " is an extrusion recipe, without " + needed);
      return false;
    }
    resolve(spec);
  } catch (const Error& e) {
    violated(r, std::string("the stored spec cannot be used: ") + e.what());
    return false;
  }
  return true;
}

// Every vertex's R^4 position is the space's embedding of its chart point, when the mesh
// carries its spec and the space has a closed-form embedding (TetGen spaces; extrusion recipes
// place their vertices by modelling steps instead).
CheckResult check_embedding_matches_space(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r =
      make("embedding_matches_space",
           "every vertex's R^4 position is the space's embedding of its chart point (within 1e-9 "
           "(1 + |X|) per coordinate)",
           "vertex");
  if (m.metadata.spec_toml.empty()) return not_applicable(r, "no spec stored");
  if (!m.has_embedding())
    return not_applicable(r, "no embedding: the geometry is the tets' edge lengths");
  Embedding embedding;
  if (!resolve_stored_spec(m, r, "a closed-form embedding",
                           [&](const SpaceSpec& spec) { embedding = space_embedding(spec); }))
    return r;
  Recorder rec{r, o.max_offenders};
  double worst = 0;
  for (size_t v = 0; v < m.chart.size() && v < m.embedding.size(); ++v) {
    Vec4 expected{};
    bool ok = true;
    try {
      expected = embedding.map(m.chart[v]);
    } catch (const Error&) {
      ok = false;
    }
    for (int c = 0; c < 4 && ok; ++c) {
      ok = close(m.embedding[v][c], expected[c]);
      if (std::isfinite(expected[c]))
        worst = std::max(worst, std::abs(m.embedding[v][c] - expected[c]));
    }
    if (!ok) rec.add(static_cast<int64_t>(v));
  }
  if (r.violations) r.note = "largest difference " + std::to_string(worst);
  return r;
}

CheckResult check_orientation(const std::vector<int8_t>& signs, const CheckOptions& o) {
  CheckResult r =
      make("chart_orientation",
           "every tet is positively oriented in the chart (CGAL exact orientation)", "tet");
  Recorder rec{r, o.max_offenders};
  for (size_t t = 0; t < signs.size(); ++t)
    if (signs[t] != 1) rec.add(static_cast<int64_t>(t));
  return r;
}

// Adjacent tets must induce opposite orientations on their shared face: this holds for any
// orientable mesh, whether or not a global chart exists.
CheckResult check_face_consistency(const std::vector<FaceScan>& faces, const CheckOptions& o) {
  CheckResult r = make("orientation_consistency",
                       "adjacent tets induce opposite orientations on their shared face", "tet");
  Recorder rec{r, o.max_offenders};
  for (const FaceScan& part : faces) part.inconsistent.merge_into(rec);
  return r;
}

// Six times the R^4 volume of the tet p0..p3. By Cauchy-Binet, the squared 3-volume spanned by
// the edges e1, e2, e3 is the sum of the squares of the four 3x3 minors of [e1 e2 e3]. Each minor
// comes straight from the edge coordinates, so a nearly flat tet keeps the absolute precision of
// a QR factorisation, which the Gram determinant (the squared volume) would lose, at a fraction
// of QR's cost.
double six_embedding_volume(const Vec4& p0, const Vec4& p1, const Vec4& p2, const Vec4& p3) {
  double u[4], v[4], w[4];
  for (int c = 0; c < 4; ++c) {
    u[c] = p1[c] - p0[c];
    v[c] = p2[c] - p0[c];
    w[c] = p3[c] - p0[c];
  }
  auto vw = [&](int i, int j) { return v[i] * w[j] - v[j] * w[i]; };
  const double m01 = vw(0, 1), m02 = vw(0, 2), m03 = vw(0, 3), m12 = vw(1, 2), m13 = vw(1, 3),
               m23 = vw(2, 3);
  const double d012 = u[0] * m12 - u[1] * m02 + u[2] * m01;
  const double d013 = u[0] * m13 - u[1] * m03 + u[3] * m01;
  const double d023 = u[0] * m23 - u[2] * m03 + u[3] * m02;
  const double d123 = u[1] * m23 - u[2] * m13 + u[3] * m12;
  return std::sqrt(d012 * d012 + d013 * d013 + d023 * d023 + d123 * d123);
}

// The R^4 volume of tet t relative to its edges: volume * 6 sqrt(2) / (rms edge)^3, which is 1
// for a regular tet.
double relative_embedding_volume(const SpaceMesh& m, size_t t) {
  if (m.has_edge_lengths()) {
    // From the lengths: 288 V^2 is the Cayley-Menger determinant.
    const TetEdgeLengths& l = m.edge_lengths[t];
    double sum_sq = 0;
    for (double x : l) sum_sq += x * x;
    const double rms = std::sqrt(sum_sq / 6.0);
    const double volume = std::sqrt(std::max(0.0, cayley_menger_tet(l)) / 288.0);
    return rms > 0 ? 6.0 * volume * std::sqrt(2.0) / (rms * rms * rms) : 0.0;
  }
  const Tet& v = m.tets[t];
  const Vec4* p[4] = {&m.embedding[v[0]], &m.embedding[v[1]], &m.embedding[v[2]],
                      &m.embedding[v[3]]};
  double sum_sq = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      for (int c = 0; c < 4; ++c) {
        const double d = (*p[a])[c] - (*p[b])[c];
        sum_sq += d * d;
      }
  const double rms = std::sqrt(sum_sq / 6.0);
  return rms > 0
             ? six_embedding_volume(*p[0], *p[1], *p[2], *p[3]) * std::sqrt(2.0) / (rms * rms * rms)
             : 0.0;
}

// The per-tet verdicts, computed in one parallel pass: each pass starts threads, which can take
// a while to be scheduled on a busy machine.
struct TetScan {
  std::vector<int8_t> chart_signs;       // cgal::exact_tet_orientations
  std::vector<double> relative_volumes;  // relative_embedding_volume
};

TetScan scan_tets(const SpaceMesh& m) {
  TetScan scan;
  scan.chart_signs.resize(m.tets.size());
  scan.relative_volumes.resize(m.tets.size());
  parallel_ranges(m.tets.size(), [&](size_t begin, size_t end) {
    cgal::exact_tet_orientations(m.chart, m.tets.data() + begin, end - begin,
                                 scan.chart_signs.data() + begin);
    for (size_t t = begin; t < end; ++t) scan.relative_volumes[t] = relative_embedding_volume(m, t);
  });
  return scan;
}

CheckResult check_embedding_volume(const std::vector<double>& relative, const CheckOptions& o) {
  CheckResult r = make("embedding_nondegenerate",
                       "every tet's R^4 volume is above a threshold relative to its edges", "tet");
  Recorder rec{r, o.max_offenders};
  double worst = INFINITY;
  for (size_t t = 0; t < relative.size(); ++t) {
    worst = std::min(worst, relative[t]);
    if (!(relative[t] > o.min_relative_volume)) rec.add(static_cast<int64_t>(t));
  }
  set_note(r, "threshold ", o.min_relative_volume, " (regular tet = 1); smallest ", worst);
  return r;
}

CheckResult check_face_manifold(const std::vector<FaceScan>& faces, const CheckOptions& o) {
  CheckResult r = make("face_manifold", "each triangle belongs to at most two tets", "tet");
  Recorder rec{r, o.max_offenders};
  for (const FaceScan& part : faces) part.non_manifold.merge_into(rec);
  return r;
}

CheckResult check_boundary(const SpaceMesh& m, const std::vector<FaceScan>& faces,
                           const CheckOptions& o) {
  CheckResult r = make("boundary",
                       "boundary triangles form closed, consistently oriented 2-manifolds, each "
                       "tagged with its boundary",
                       "face");
  Recorder rec{r, o.max_offenders};
  // The faces used by exactly one tet, oriented outward, in key order.
  std::vector<FaceKey> open_keys;
  std::vector<Tri> open_tris;
  for (const FaceScan& part : faces)
    for (const OpenFace& f : part.open) {
      open_keys.push_back(f.key);
      open_tris.push_back(f.oriented);
    }
  std::vector<std::string> problems;
  // Every open face is tagged exactly once, with a valid id.
  std::vector<bool> tagged(open_keys.size(), false);
  std::vector<std::vector<Tri>> faces_by_id(m.boundary_names.size());
  for (size_t f = 0; f < m.boundary_faces.size(); ++f) {
    const BoundaryFace& bf = m.boundary_faces[f];
    const FaceKey key = make_face_key(bf.vertices[0], bf.vertices[1], bf.vertices[2]);
    const bool valid_id =
        bf.boundary_id >= 0 && static_cast<size_t>(bf.boundary_id) < m.boundary_names.size();
    const auto it = std::lower_bound(open_keys.begin(), open_keys.end(), key);
    const bool open = it != open_keys.end() && *it == key;
    const auto index = static_cast<size_t>(it - open_keys.begin());
    if (!open || tagged[index] || !valid_id) {
      rec.add(static_cast<int64_t>(f));
      continue;
    }
    tagged[index] = true;
    faces_by_id[bf.boundary_id].push_back(open_tris[index]);
  }
  const auto untagged = static_cast<size_t>(std::count(tagged.begin(), tagged.end(), false));
  if (untagged) {
    r.violations += untagged;
    problems.push_back(std::to_string(untagged) + " boundary triangles carry no boundary tag");
  }
  // Each tagged boundary is closed and consistently oriented: every directed edge is matched
  // by exactly one reversed edge within the same boundary.
  std::vector<uint64_t> directed;
  for (size_t id = 0; id < faces_by_id.size(); ++id) {
    const std::vector<Tri>& tris = faces_by_id[id];
    if (tris.empty()) continue;
    directed.clear();
    for (const Tri& t : tris)
      for (int k = 0; k < 3; ++k) directed.push_back(pack_pair(t[k], t[(k + 1) % 3]));
    std::sort(directed.begin(), directed.end());
    auto uses = [&](uint64_t e) {
      const auto [lo, hi] = std::equal_range(directed.begin(), directed.end(), e);
      return hi - lo;
    };
    size_t bad_edges = 0;
    for (size_t i = 0; i < directed.size();) {
      size_t j = i + 1;
      while (j < directed.size() && directed[j] == directed[i]) ++j;
      const uint64_t e = directed[i];
      const uint64_t reversed = e << 32 | e >> 32;
      if (j - i != 1 || uses(reversed) != 1) ++bad_edges;
      i = j;
    }
    // Matched edges make the surface closed; CGAL's is_polygon_soup_a_polygon_mesh judges the
    // rest (consistent orientation, edge- and vertex-manifoldness) without building a mesh,
    // which would cost more than every other boundary test together.
    if (bad_edges || !cgal::is_polygon_mesh_soup(tris)) {
      r.violations += std::max<size_t>(bad_edges, 1);
      problems.push_back("boundary '" + m.boundary_names[id] + "' is not a closed, oriented " +
                         "2-manifold (" + std::to_string(bad_edges) + " unmatched edges)");
    }
  }
  for (size_t i = 0; i < problems.size(); ++i) r.note += (i ? "; " : "") + problems[i];
  return r;
}

CheckResult check_vertex_links(const SpaceMesh& m, const VertexScan& scan, const CheckOptions& o) {
  CheckResult r = make("vertex_manifold",
                       "the link of every interior vertex is a sphere, of every boundary vertex a "
                       "disc",
                       "vertex");
  Recorder rec{r, o.max_offenders};
  // A glued copy has no tets of its own in the glued topology: its representative stands for it.
  for (size_t v = 0; v < m.chart.size(); ++v)
    if (!scan.manifold_link[v] &&
        (m.glued_vertex.size() != m.chart.size() || m.glued_vertex[v] == static_cast<int32_t>(v)))
      rec.add(static_cast<int64_t>(v));
  return r;
}

struct QuadHash {
  size_t operator()(const std::array<int32_t, 4>& q) const {
    uint64_t h = 0;
    for (int32_t x : q) h = (h ^ static_cast<uint32_t>(x)) * 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

// For meshes built from prisms: every quad shared by two prisms is split by the same diagonal on
// both sides, and each prism's tets use exactly one diagonal per quad.
CheckResult check_prism_splits(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r =
      make("prism_splits",
           "every quad shared by two prisms is split by the same diagonal on both sides", "prism");
  Recorder rec{r, o.max_offenders};
  const PrismRecord& pr = m.prisms;
  if (pr.prism_vertices.empty()) return not_applicable(r, "not built from prisms");
  if (pr.tet_prism.size() != m.tets.size())
    return violated(r, "tet_prism has " + std::to_string(pr.tet_prism.size()) + " entries for " +
                           std::to_string(m.tets.size()) + " tets");
  // Prism -> its tets, in tet order (CSR).
  const size_t np = pr.prism_vertices.size();
  std::vector<int32_t> start(np + 1, 0);
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const int32_t p = pr.tet_prism[t];
    if (p == -1) continue;  // a tet not made from a prism (e.g. a welded apex)
    if (p < 0 || static_cast<size_t>(p) >= np) {
      rec.add(-1);
      continue;
    }
    ++start[p + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int32_t> tets_of(start.back());
  std::vector<int32_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const int32_t p = pr.tet_prism[t];
    if (p >= 0 && static_cast<size_t>(p) < np) tets_of[fill[p]++] = static_cast<int32_t>(t);
  }
  auto has_edge = [&](size_t p, int32_t a, int32_t b) {
    for (int32_t i = start[p]; i < start[p + 1]; ++i) {
      const Tet& v = m.tets[tets_of[i]];
      if (std::count(v.begin(), v.end(), a) && std::count(v.begin(), v.end(), b)) return true;
    }
    return false;
  };
  // quad (sorted corners) -> diagonal of the first prism seen
  std::unordered_map<std::array<int32_t, 4>, uint64_t, QuadHash> seen;
  seen.reserve(np * 3);
  for (size_t p = 0; p < np; ++p) {
    const auto& v = pr.prism_vertices[p];
    bool bad = start[p + 1] - start[p] != 3;
    for (int q = 0; q < 3 && !bad; ++q) {
      const int32_t a = v[q], b = v[(q + 1) % 3], a2 = v[q + 3], b2 = v[(q + 1) % 3 + 3];
      const bool d1 = has_edge(p, a, b2);
      const bool d2 = has_edge(p, b, a2);
      if (d1 == d2) {
        bad = true;
        break;
      }
      const auto [lo, hi] = d1 ? std::minmax(a, b2) : std::minmax(b, a2);
      const uint64_t diagonal = pack_pair(lo, hi);
      std::array<int32_t, 4> key{a, b, a2, b2};
      std::sort(key.begin(), key.end());
      const auto [it, inserted] = seen.emplace(key, diagonal);
      if (!inserted && it->second != diagonal) bad = true;
    }
    if (bad) rec.add(static_cast<int64_t>(p));
  }
  return r;
}

// Edge-length geometry: every face and tet realisable by its lengths. Each Cayley-Menger
// determinant is normalised by the mean squared edge length (to the power 2 for a triangle, 3
// for a tet) and by its value for the regular simplex, so that a regular face or tet gives 1 and
// the bound kMinRelativeCayleyMenger is scale-free.
constexpr double kMinRelativeCayleyMenger = 1e-12;

CheckResult check_edge_lengths_realisable(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("edge_lengths_realisable",
                       "every tet's six edge lengths are those of a real tet: positive "
                       "Cayley-Menger determinants for its four faces and itself (relative to the "
                       "regular simplex, above 1e-12)",
                       "tet");
  if (!m.has_edge_lengths())
    return not_applicable(r, "the mesh has no edge lengths (its geometry is the embedding)");
  Recorder rec{r, o.max_offenders};
  double worst = INFINITY;
  for (size_t t = 0; t < m.edge_lengths.size(); ++t) {
    const double relative = relative_cayley_menger(m.edge_lengths[t]);
    worst = std::min(worst, relative);
    if (!(relative > kMinRelativeCayleyMenger)) rec.add(static_cast<int64_t>(t));
  }
  set_note(r, "smallest relative determinant ", worst);
  return r;
}

// Records each tet with an edge e (kTetEdgeVertices, from vertex a to b) for which
// edge_bad(t, e, a, b) holds. Every edge is looked at, also after a bad one, so edge_bad may
// gather figures.
template <typename EdgeBad>
void record_tets_with_bad_edges(const SpaceMesh& m, Recorder& rec, const EdgeBad& edge_bad) {
  for (size_t t = 0; t < m.tets.size() && t < m.edge_lengths.size(); ++t) {
    bool bad = false;
    for (int e = 0; e < 6; ++e) {
      const int32_t a = m.tets[t][kTetEdgeVertices[e][0]], b = m.tets[t][kTetEdgeVertices[e][1]];
      bad = edge_bad(t, e, a, b) || bad;
    }
    if (bad) rec.add(static_cast<int64_t>(t));
  }
}

// A metric space's lengths are its metric's: with the spec stored, every edge's length is
// recomputed (the same 5-point Gauss-Legendre quadrature) and compared within 1e-9 relative, far
// above the rounding of a file round trip, far below a changed digit.
CheckResult check_edge_lengths_match_space(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("edge_lengths_match_space",
                       "every edge length is the stored metric's length of its chart segment "
                       "(within 1e-9 relative)",
                       "tet");
  if (!m.has_edge_lengths() || m.metadata.spec_toml.empty())
    return not_applicable(r,
                          m.has_edge_lengths() ? "no spec stored" : "the mesh has no edge lengths");
  Metric metric;
  if (!resolve_stored_spec(m, r, "a metric", [&](const SpaceSpec& spec) {
        metric = resolve_builtin_space(spec).metric;
      }))
    return r;
  if (!metric) return not_applicable(r, "the stored space has no metric");
  Recorder rec{r, o.max_offenders};
  double worst = 0;
  record_tets_with_bad_edges(m, rec, [&](size_t t, int e, int32_t a, int32_t b) {
    double expected = NAN;
    try {
      expected = metric_segment_length(metric, m.chart[a], m.chart[b]);
    } catch (const Error&) {
    }
    const double difference = std::abs(m.edge_lengths[t][e] - expected);
    if (std::isfinite(difference)) worst = std::max(worst, difference / expected);
    return !(difference <= 1e-9 * expected);
  });
  set_note(r, "largest relative difference ", worst);
  return r;
}

// An edge shared by several tets has one length: per-tet records must agree (within 1e-9
// relative, far above the rounding of a file round trip, far below any real difference).
CheckResult check_edge_lengths_shared(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("edge_lengths_shared",
                       "tets sharing an edge (hence the two sides of every interior face) give it "
                       "the same length, within 1e-9 relative",
                       "tet");
  if (!m.has_edge_lengths()) return not_applicable(r, "the mesh has no edge lengths");
  Recorder rec{r, o.max_offenders};
  std::unordered_map<uint64_t, double> first;
  first.reserve(m.tets.size() * 2);
  double worst = 0;
  record_tets_with_bad_edges(m, rec, [&](size_t t, int e, int32_t a, int32_t b) {
    const double length = m.edge_lengths[t][e];
    const auto [it, added] = first.emplace(pack_pair(std::min(a, b), std::max(a, b)), length);
    if (added) return false;
    const double difference = std::abs(it->second - length);
    worst = std::max(worst, difference / std::max(std::abs(it->second), 1e-300));
    return !(difference <= 1e-9 * std::abs(it->second));
  });
  set_note(r, "largest relative difference ", worst);
  return r;
}

// The smooth data, where the mesh carries it: every vertex's normal and Jacobian pass
// vertex_smooth_data_problem, and the normal lies within kMaxNormalFacetAngleDeg of the
// volume-weighted mean of the R^4 normals of the tets around the vertex (README, "Checks", gives
// the bound's reasons and the angles the built-in spaces reach).
CheckResult check_vertex_normals(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("vertex_normals",
                       "vertex normals are finite (or all-NaN where undefined), unit within 1e-6, "
                       "orthogonal to the Jacobian within 1e-6 and within 30 degrees of the "
                       "mean R^4 normal of the incident tets",
                       "vertex");
  Recorder rec{r, o.max_offenders};
  const size_t nv = m.chart.size();
  const bool has_normals = !m.vertex_normals.empty(), has_jacobians = !m.vertex_jacobians.empty();
  if (!has_normals && !has_jacobians)
    return not_applicable(r, "the mesh carries no vertex normals");
  if ((has_normals && m.vertex_normals.size() != nv) ||
      (has_jacobians && m.vertex_jacobians.size() != nv))
    return violated(r, std::to_string(m.vertex_normals.size()) + " normals and " +
                           std::to_string(m.vertex_jacobians.size()) + " Jacobians for " +
                           std::to_string(nv) + " vertices");
  std::vector<uint8_t> bad(nv, 0);
  std::vector<uint8_t> defined(nv, 0);
  parallel_ranges(nv, [&](size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) {
      const Vec4* normal = has_normals ? &m.vertex_normals[v] : nullptr;
      bad[v] = !vertex_smooth_data_problem(normal, has_jacobians ? &m.vertex_jacobians[v] : nullptr)
                    .empty();
      defined[v] = !bad[v] && normal && std::isfinite((*normal)[0]);
    }
  });
  // The angle between each vertex's normal and the mesh's own normal there: the mean of the R^4
  // normals of the tets around it, weighted by their 3-volumes.
  std::vector<Vec4> mesh_normal(nv, Vec4{0, 0, 0, 0});
  if (has_normals) {
    for (size_t t = 0; t < m.tets.size(); ++t) {
      const Tet& tet = m.tets[t];
      const Vec4& e0 = m.embedding[tet[0]];
      const Vec4 facet = hyperplane_normal(
          sub(m.embedding[tet[1]], e0), sub(m.embedding[tet[2]], e0), sub(m.embedding[tet[3]], e0));
      const Vec4 weighted = scale(facet, embedding_volume(m, static_cast<int32_t>(t)));
      for (int32_t v : tet) mesh_normal[v] = add(mesh_normal[v], weighted);
    }
  }
  std::vector<double> worst(nv, 0.0);
  for (size_t v = 0; v < nv; ++v) {
    if (!defined[v] || norm(mesh_normal[v]) == 0) continue;  // degenerate tets: reported above
    const double cosine =
        std::clamp(dot(normalized(mesh_normal[v]), m.vertex_normals[v]), -1.0, 1.0);
    worst[v] = std::acos(cosine) * 180.0 / M_PI;
  }
  size_t worst_vertex = 0, undefined = 0;
  for (size_t v = 0; v < nv; ++v) {
    if (worst[v] > worst[worst_vertex]) worst_vertex = v;
    undefined += !bad[v] && !defined[v] && has_normals;
    if (bad[v] || worst[v] > kMaxNormalFacetAngleDeg) rec.add(static_cast<int64_t>(v));
  }
  std::ostringstream note;
  note.precision(3);
  if (has_normals)
    note << "largest angle to the mean normal of the incident tets " << worst[worst_vertex]
         << " deg at vertex " << worst_vertex << " (bound " << kMaxNormalFacetAngleDeg << " deg); "
         << undefined << " vertices without a smooth normal";
  else
    note << "Jacobians only";
  r.note = note.str();
  return r;
}

// The glued (quotient) topology of a mesh with gluing: vertices replaced by their
// representatives, in the tets and the boundary faces. The face, boundary and link checks run on
// it, since on the glued space a face glued to its copy is interior and a vertex's link runs
// through the tets around all of its copies.
SpaceMesh glued_topology(const SpaceMesh& m) {
  SpaceMesh q;
  q.chart.resize(m.chart.size());
  q.tets = glued_tets(m);
  q.boundary_names = m.boundary_names;
  q.boundary_faces = m.boundary_faces;
  for (BoundaryFace& f : q.boundary_faces)
    for (int32_t& v : f.vertices) v = m.glued_vertex[v];
  return q;
}

bool valid_gluing_map(const SpaceMesh& m) {
  if (m.glued_vertex.size() != m.chart.size()) return false;
  for (int32_t g : m.glued_vertex)
    if (g < 0 || static_cast<size_t>(g) >= m.chart.size() || m.glued_vertex[g] != g) return false;
  return true;
}

// The glued-face checks apply only where something is glued, and can only run on a valid gluing
// map with neighbours. Returns false, with r marked not applicable or failed, when they cannot.
bool glued_face_check_can_run(const SpaceMesh& m, CheckResult& r) {
  if (m.glued_vertex.empty()) {
    not_applicable(r, "nothing is glued");
    return false;
  }
  if (!valid_gluing_map(m) || m.neighbors.size() != m.tets.size()) {
    violated(r, "the gluing map is out of range or not idempotent, or neighbours are missing");
    return false;
  }
  return true;
}

// Records each tet with a glued face f for which face_bad(t, f, u) holds, u the tet across f.
// Every glued face is looked at, also after a bad one, so face_bad may gather figures.
template <typename FaceBad>
void record_tets_with_bad_glued_faces(const SpaceMesh& m, Recorder& rec, const FaceBad& face_bad) {
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto tet = static_cast<int32_t>(t);
    bool bad = false;
    for (int f = 0; f < 4; ++f)
      if (is_glued_face(m, tet, f)) bad = face_bad(tet, f, m.neighbors[t][f]) || bad;
    if (bad) rec.add(tet);
  }
}

// Every glued face is paired exactly once, with a face of its neighbour made of the glued copies
// of its vertices, and the two copies are congruent: their three R^4 edge lengths agree within
// 1e-9 of the longest (the walk's passage assumes the shared triangle is the same on both sides).
CheckResult check_glued_faces(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("glued_faces",
                       "each glued face is paired exactly once, with a congruent copy (R^4 edge "
                       "lengths within 1e-9)",
                       "tet");
  if (!glued_face_check_can_run(m, r)) return r;
  Recorder rec{r, o.max_offenders};
  size_t pairs = 0;
  double worst = 0;
  record_tets_with_bad_glued_faces(m, rec, [&](int32_t t, int f, int32_t u) {
    // The faces of u made of the same representatives: exactly one, and it points back at t.
    int32_t here[3], rep[3];
    for (int k = 0; k < 3; ++k) {
      here[k] = m.tets[t][kTetFaceVertices[f][k]];
      rep[k] = m.glued_vertex[here[k]];
    }
    int matches = 0, match_face = -1;
    for (int g = 0; g < 4; ++g) {
      int found = 0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          found += m.glued_vertex[m.tets[u][kTetFaceVertices[g][l]]] == rep[k];
      if (found == 3) {
        ++matches;
        match_face = g;
      }
    }
    if (matches != 1 || m.neighbors[u][match_face] != t) return true;
    if (t < u) ++pairs;
    // A gluing map that sends two of the face's vertices to one representative still counts
    // three matches above; a representative met by none of the partner's vertices is a bad face.
    int32_t there[3] = {-1, -1, -1};
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) {
        const int32_t v = m.tets[u][kTetFaceVertices[match_face][l]];
        if (m.glued_vertex[v] == rep[k]) there[k] = v;
      }
    if (there[0] < 0 || there[1] < 0 || there[2] < 0) return true;
    double longest = 0, diff = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = norm(sub(m.embedding[here[k]], m.embedding[here[(k + 1) % 3]]));
      const double b = norm(sub(m.embedding[there[k]], m.embedding[there[(k + 1) % 3]]));
      longest = std::max(longest, std::max(a, b));
      diff = std::max(diff, std::abs(a - b));
    }
    worst = std::max(worst, longest > 0 ? diff / longest : 0.0);
    return !(diff <= 1e-9 * longest);
  });
  set_note(r, pairs, " glued face pairs; largest relative edge-length difference ", worst);
  return r;
}

// Every glued face pair meets with opposite orientations: listed outward from its positively
// oriented tet (kTetFaceVertices), the face's representatives run one way round and its partner's
// the other, as across any interior face of an oriented mesh. A gluing by a reflection (the two
// tets on the same side of the face they share) fails here though its faces are congruent.
CheckResult check_glued_orientation(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("glued_orientation",
                       "each glued face pair is listed oppositely by its two tets (the gluing "
                       "keeps the orientation)",
                       "tet");
  if (!glued_face_check_can_run(m, r)) return r;
  Recorder rec{r, o.max_offenders};
  auto outward = [&](int32_t t, int f) {
    std::array<int32_t, 3> rep{};
    for (int k = 0; k < 3; ++k) rep[k] = m.glued_vertex[m.tets[t][kTetFaceVertices[f][k]]];
    return rep;
  };
  record_tets_with_bad_glued_faces(m, rec, [&](int32_t t, int f, int32_t u) {
    const std::array<int32_t, 3> here = outward(t, f);
    bool opposite = false;
    for (int g = 0; g < 4 && !opposite; ++g) {
      const std::array<int32_t, 3> there = outward(u, g);
      for (int k = 0; k < 3; ++k)
        if (there[k] == here[0])
          opposite = there[(k + 1) % 3] == here[2] && there[(k + 2) % 3] == here[1];
    }
    return !opposite;
  });
  return r;
}

// The recorded gluing (options periodic, twist and domain, as generate writes them) carries every
// vertex's chart position to its representative's within 1e-9 of the box's size
// (glued_chart_image): a representative that is some other copy (a pairing turned the wrong way,
// or by translation where a turn is recorded) is caught here even where its faces still match.
CheckResult check_gluing_map(const SpaceMesh& m, const CheckOptions& o) {
  CheckResult r = make("gluing_map",
                       "each glued copy's chart position goes to its representative's under the "
                       "recorded gluing (periodic, twist)",
                       "vertex");
  const auto& options = m.metadata.options;
  const auto periodic = options.find("periodic");
  const auto domain = options.find("domain");
  if (m.glued_vertex.empty() || periodic == options.end() || domain == options.end())
    return not_applicable(r,
                          m.glued_vertex.empty() ? "nothing is glued" : "no recorded periodic box");
  Recorder rec{r, o.max_offenders};
  Domain box;
  std::array<bool, 3> axes{};
  int quarter_turns = 0;
  try {
    box = parse_domain(domain->second);
    axes = parse_periodic_axes(periodic->second);
    const auto twist = options.find("twist");
    quarter_turns = parse_twist(twist == options.end() ? "" : twist->second);
  } catch (const Error& e) {
    return violated(r, std::string("the recorded gluing does not parse: ") + e.what());
  }
  if (!valid_gluing_map(m)) return violated(r, "the gluing map is out of range or not idempotent");
  double size = 0;
  for (int axis = 0; axis < 3; ++axis) size = std::max(size, box.box_max[axis] - box.box_min[axis]);
  double worst = 0;
  for (size_t v = 0; v < m.chart.size(); ++v) {
    const Vec3 image = glued_chart_image(box, axes, quarter_turns, m.chart[v]);
    const double miss = norm(sub(image, m.chart[m.glued_vertex[v]]));
    worst = std::max(worst, miss);
    if (!(miss <= 1e-9 * size)) rec.add(static_cast<int64_t>(v));
  }
  const std::string twist = quarter_turns ? ", twist " + options.at("twist") : "";
  set_note(r, "periodic ", periodic->second, twist, "; largest miss ", worst);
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
  report.results.push_back(check_w_array(mesh, options));
  report.results.push_back(check_embedding_matches_space(mesh, options));
  if (report.results[0].passed()) {
    const TetScan tets = scan_tets(mesh);
    const bool glued = valid_gluing_map(mesh);
    const SpaceMesh quotient = glued ? glued_topology(mesh) : SpaceMesh{};
    const SpaceMesh& topology = glued ? quotient : mesh;
    const VertexScan vertices = scan_vertices(topology, options.max_offenders);
    report.results.push_back(check_orientation(tets.chart_signs, options));
    report.results.push_back(check_face_consistency(vertices.faces, options));
    report.results.push_back(check_embedding_volume(tets.relative_volumes, options));
    report.results.push_back(check_face_manifold(vertices.faces, options));
    report.results.push_back(check_boundary(topology, vertices.faces, options));
    report.results.push_back(check_vertex_links(mesh, vertices, options));
    report.results.push_back(check_prism_splits(mesh, options));
    report.results.push_back(check_vertex_normals(mesh, options));
    report.results.push_back(check_edge_lengths_realisable(mesh, options));
    report.results.push_back(check_edge_lengths_shared(mesh, options));
    report.results.push_back(check_edge_lengths_match_space(mesh, options));
    report.results.push_back(check_glued_faces(mesh, options));
    report.results.push_back(check_glued_orientation(mesh, options));
    report.results.push_back(check_gluing_map(mesh, options));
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
