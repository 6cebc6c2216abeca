// The 2D .bases file. Layout (every value little-endian, as the 3D .bases file's):
//   magic "SMBAS2D\0" (8 bytes), u32 version (2; 1 is read too), u32 flags (bit 0: the mesh has
//   a chart; bit 1, version 2 only: the smooth-surface records follow the triangles),
//   u64 vertex count V, u64 triangle count T, f64 period[2], f64 max_edge,
//   string space, u32 parameter count then (string name, f64 value) each, u32 boundary-name
//   count then string each (a string: u32 length, then its bytes),
//   V vertex records: f64 chart x, y, f64 embedding x, y, z (40 bytes),
//   T triangle records: i32 vertex[3], i32 edge boundary id[3], i32 neighbour[3],
//   f64 edge length[3] (edge e from vertex e to e + 1; 60 bytes),
//   with flag bit 1, V smooth-surface records: f64 normal[3], f64 d/dx[3], f64 d/dy[3] (72 bytes),
//   u64 FNV-1a 64 of every byte before it.
#include "spacemesh/io/bases_2d_file.h"

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/content_hash.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

constexpr char kMagic2D[8] = {'S', 'M', 'B', 'A', 'S', '2', 'D', '\0'};
constexpr char kMagic3D[8] = {'S', 'M', 'B', 'A', 'S', 'E', 'S', '\0'};
constexpr uint32_t kVersion2D = 2;
constexpr uint32_t kOldestVersion2D = 1;  // no smooth-surface records: normals are estimated
constexpr uint32_t kFlagChart = 1;
constexpr uint32_t kFlagSmooth = 2;  // version 2: vertex normals and Jacobians follow
constexpr size_t kVertexRecord = 5 * 8;
constexpr size_t kTriangleRecord = 9 * 4 + 3 * 8;
constexpr size_t kSmoothRecord = 9 * 8;
// How far a stored unit normal's length may be from 1, and how far from orthogonal to a Jacobian
// column (relative to the column's length): the 3D .bases file's bounds (docs/bases_format.md).
constexpr double kUnitTolerance = 1e-6;
constexpr uint32_t kMaxString = 1 << 16;

class Writer {
 public:
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    out_.append(reinterpret_cast<const char*>(c), n);
  }
  void u32(uint32_t v) {
    unsigned char b[4];
    for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    bytes(b, 4);
  }
  void u64(uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    bytes(b, 8);
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f64(double v) {
    uint64_t u = 0;
    std::memcpy(&u, &v, 8);
    u64(u);
  }
  void text(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  std::string& data() { return out_; }

 private:
  std::string out_;
};

// Every read checks that the bytes are there first; a short file is an Error naming the field.
class Reader {
 public:
  Reader(const std::string& data, size_t end, const std::string& path)
      : data_(data), end_(end), path_(path) {}
  void need(uint64_t n, const char* what) const {
    if (n > end_ - at_)
      throw Error(path_ + ": truncated 2D .bases file (" + what + " needs " + std::to_string(n) +
                  " bytes at offset " + std::to_string(at_) + ", " + std::to_string(end_ - at_) +
                  " left)");
  }
  uint32_t u32(const char* what) {
    need(4, what);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(byte(at_ + i)) << (8 * i);
    at_ += 4;
    return v;
  }
  uint64_t u64(const char* what) {
    need(8, what);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(byte(at_ + i)) << (8 * i);
    at_ += 8;
    return v;
  }
  int32_t i32(const char* what) { return static_cast<int32_t>(u32(what)); }
  double f64(const char* what) {
    const uint64_t u = u64(what);
    double v = 0;
    std::memcpy(&v, &u, 8);
    return v;
  }
  std::string text(const char* what) {
    const uint32_t n = u32(what);
    if (n > kMaxString)
      throw Error(path_ + ": corrupt 2D .bases file (" + what + " is " + std::to_string(n) +
                  " bytes long; at most " + std::to_string(kMaxString) + ")");
    need(n, what);
    std::string s = data_.substr(at_, n);
    at_ += n;
    return s;
  }
  size_t left() const { return end_ - at_; }

 private:
  unsigned char byte(size_t i) const { return static_cast<unsigned char>(data_[i]); }
  const std::string& data_;
  size_t end_;
  size_t at_ = sizeof kMagic2D;
  const std::string& path_;
};

// Whether the mesh carries the smooth surface (SpaceMesh2D::normals and ::jacobians) for every
// vertex; a mesh with only part of it is a caller's bug, refused rather than written half.
bool has_smooth_surface(const SpaceMesh2D& mesh, const std::string& path) {
  if (mesh.normals.empty() && mesh.jacobians.empty()) return false;
  if (mesh.normals.size() != mesh.embedding.size() ||
      mesh.jacobians.size() != mesh.embedding.size())
    throw Error(path + ": cannot write the 2D .bases file: the mesh has " +
                std::to_string(mesh.normals.size()) + " vertex normals and " +
                std::to_string(mesh.jacobians.size()) + " Jacobians for " +
                std::to_string(mesh.embedding.size()) + " vertices");
  return true;
}

bool all_finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
bool all_nan(const Vec3& v) {
  return std::isnan(v[0]) && std::isnan(v[1]) && std::isnan(v[2]);
}

std::string vector_text(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return out.str();
}

// The smooth-surface records as the generator writes them (docs/spaces_2d.md): a vertex has a
// unit normal, or none (all three NaN: the cone's apex); its Jacobian columns are both finite, or
// both all NaN (Flamm's horizon, where dw/dr is unbounded), and a vertex without a normal has no
// Jacobian. Where both exist the normal is orthogonal to the columns and on the side of the
// triangles' winding, det(d/dx, d/dy, n) > 0. Anything else is refused naming the vertex, after
// `context` ("corrupt 2D .bases file" on read; on write, so that a file written is one read).
void validate_smooth_surface(const SpaceMesh2D& mesh, const std::string& path,
                             const std::string& context) {
  const auto fail = [&](size_t v, const std::string& what) {
    throw Error(path + ": " + context + " (vertex " + std::to_string(v) + "'s " + what + ")");
  };
  for (size_t v = 0; v < mesh.normals.size(); ++v) {
    const Vec3& n = mesh.normals[v];
    const auto& j = mesh.jacobians[v];
    const bool has_normal = all_finite(n);
    if (!has_normal && !all_nan(n))
      fail(v, "normal " + vector_text(n) + " is neither finite nor all NaN (no normal)");
    if (has_normal && !(std::abs(norm(n) - 1) <= kUnitTolerance))
      fail(v, "normal " + vector_text(n) + " has length " + std::to_string(norm(n)) + ", not 1");
    const bool has_jacobian = all_finite(j[0]) && all_finite(j[1]);
    if (!has_jacobian && !(all_nan(j[0]) && all_nan(j[1])))
      fail(v, "Jacobian " + vector_text(j[0]) + ", " + vector_text(j[1]) +
                  " is neither finite nor all NaN (no Jacobian)");
    if (!has_jacobian) continue;
    if (!has_normal) fail(v, "Jacobian is finite but it has no normal");
    for (int c = 0; c < 2; ++c)
      if (!(std::abs(dot(n, j[c])) <= kUnitTolerance * norm(j[c])))
        fail(v, "normal " + vector_text(n) + " is not orthogonal to its Jacobian column " +
                    (c == 0 ? "d/dx " : "d/dy ") + vector_text(j[c]));
    if (!(dot(cross(j[0], j[1]), n) > 0))
      fail(v, "normal " + vector_text(n) + " is on the wrong side (det(d/dx, d/dy, n) <= 0)");
  }
}

std::array<double, 3> edge_lengths(const SpaceMesh2D& mesh, size_t t) {
  const auto& tri = mesh.triangles[t];
  std::array<double, 3> l{};
  for (int e = 0; e < 3; ++e)
    l[e] = norm(sub(mesh.embedding[tri[(e + 1) % 3]], mesh.embedding[tri[e]]));
  return l;
}

}  // namespace

void write_bases_2d(const SpaceMesh2D& mesh, const std::string& path) {
  const auto neighbours = triangle_neighbours_2d(mesh);
  const bool smooth = has_smooth_surface(mesh, path);
  if (smooth) validate_smooth_surface(mesh, path, "cannot write the 2D .bases file");
  AtomicOutput output(path);
  Writer w;
  w.bytes(kMagic2D, sizeof kMagic2D);
  w.u32(kVersion2D);
  w.u32((has_chart_2d(mesh) ? kFlagChart : 0) | (smooth ? kFlagSmooth : 0));
  w.u64(mesh.embedding.size());
  w.u64(mesh.triangles.size());
  w.f64(mesh.period[0]);
  w.f64(mesh.period[1]);
  w.f64(mesh.max_edge);
  w.text(mesh.space);
  w.u32(static_cast<uint32_t>(mesh.parameters.size()));
  for (const auto& [name, value] : mesh.parameters) {
    w.text(name);
    w.f64(value);
  }
  w.u32(static_cast<uint32_t>(mesh.boundary_names.size()));
  for (const std::string& name : mesh.boundary_names) w.text(name);
  for (size_t v = 0; v < mesh.embedding.size(); ++v) {
    w.f64(mesh.chart[v][0]);
    w.f64(mesh.chart[v][1]);
    for (double c : mesh.embedding[v]) w.f64(c);
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int32_t v : mesh.triangles[t]) w.i32(v);
    for (int32_t b : mesh.edge_boundary[t]) w.i32(b);
    for (int32_t n : neighbours[t]) w.i32(n);
    for (double l : edge_lengths(mesh, t)) w.f64(l);
  }
  if (smooth)
    for (size_t v = 0; v < mesh.embedding.size(); ++v) {
      for (double c : mesh.normals[v]) w.f64(c);
      for (const Vec3& column : mesh.jacobians[v])
        for (double c : column) w.f64(c);
    }
  w.u64(fnv1a64(w.data().data(), w.data().size()));
  {
    std::ofstream out(output.temp_path(), std::ios::binary);
    out.write(w.data().data(), static_cast<std::streamsize>(w.data().size()));
    if (!out) throw Error(path + ": cannot write the 2D .bases file");
  }
  output.commit();
}

bool is_bases_2d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof kMagic2D] = {};
  return in.read(magic, sizeof magic) && std::memcmp(magic, kMagic2D, sizeof magic) == 0;
}

bool starts_with_bases_2d_magic(const std::string& bytes) {
  return bytes.size() >= sizeof kMagic2D &&
         std::memcmp(bytes.data(), kMagic2D, sizeof kMagic2D) == 0;
}

SpaceMesh2D read_bases_2d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the 2D .bases file");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_bases_2d(data, path);
}

SpaceMesh2D parse_bases_2d(const std::string& data, const std::string& path) {
  if (data.size() < sizeof kMagic2D + 8)
    throw Error(path + ": not a 2D .bases file (" + std::to_string(data.size()) + " bytes)");
  if (std::memcmp(data.data(), kMagic3D, sizeof kMagic3D) == 0)
    throw Error(path + ": is a 3D .bases file; this command takes a 2D space-mesh");
  if (std::memcmp(data.data(), kMagic2D, sizeof kMagic2D) != 0)
    throw Error(path + ": not a 2D .bases file (bad magic number)");
  const size_t end = data.size() - 8;
  uint64_t stored = 0;
  for (int i = 0; i < 8; ++i)
    stored |= static_cast<uint64_t>(static_cast<unsigned char>(data[end + i])) << (8 * i);
  if (stored != fnv1a64(data.data(), end))
    throw Error(path + ": corrupt 2D .bases file (checksum mismatch: truncated or altered)");
  Reader r(data, end, path);
  const uint32_t version = r.u32("version");
  if (version < kOldestVersion2D || version > kVersion2D)
    throw Error(path + ": unsupported 2D .bases version " + std::to_string(version) +
                " (this build reads versions " + std::to_string(kOldestVersion2D) + " to " +
                std::to_string(kVersion2D) + ")");
  const uint32_t flags = r.u32("flags");
  const uint32_t known = version >= 2 ? kFlagChart | kFlagSmooth : kFlagChart;
  if ((flags & ~known) != 0)
    throw Error(path + ": corrupt 2D .bases file (unknown flags " + std::to_string(flags) +
                " for version " + std::to_string(version) + ")");
  const bool smooth = (flags & kFlagSmooth) != 0;
  const size_t vertex_bytes = kVertexRecord + (smooth ? kSmoothRecord : 0);
  const uint64_t vertices = r.u64("vertex count"), triangles = r.u64("triangle count");
  SpaceMesh2D mesh;
  mesh.period = {r.f64("period"), r.f64("period")};
  mesh.max_edge = r.f64("max_edge");
  if (!(mesh.max_edge >= 0) || !std::isfinite(mesh.max_edge))
    throw Error(path + ": corrupt 2D .bases file (max_edge " + std::to_string(mesh.max_edge) + ")");
  mesh.space = r.text("space");
  for (uint32_t n = r.u32("parameter count"), i = 0; i < n; ++i) {
    r.need(8, "parameter");  // each takes at least its length and value
    std::string name = r.text("parameter name");
    mesh.parameters[name] = r.f64("parameter value");
  }
  for (uint32_t n = r.u32("boundary-name count"), i = 0; i < n; ++i) {
    r.need(4, "boundary name");
    mesh.boundary_names.push_back(r.text("boundary name"));
  }
  // The records must fill the rest exactly; checked before anything is allocated.
  if (vertices > r.left() / vertex_bytes ||
      triangles > (r.left() - vertices * vertex_bytes) / kTriangleRecord ||
      r.left() != vertices * vertex_bytes + triangles * kTriangleRecord)
    throw Error(path + ": corrupt 2D .bases file (" + std::to_string(vertices) + " vertices and " +
                std::to_string(triangles) + " triangles do not fill the " +
                std::to_string(r.left()) + " bytes of records)");
  if (((flags & kFlagChart) != 0) != has_chart_2d(mesh))
    throw Error(path + ": corrupt 2D .bases file (the chart flag does not match the space '" +
                mesh.space + "')");
  mesh.chart.resize(vertices);
  mesh.embedding.resize(vertices);
  for (uint64_t v = 0; v < vertices; ++v) {
    mesh.chart[v] = {r.f64("chart"), r.f64("chart")};
    for (double& c : mesh.embedding[v]) c = r.f64("embedding");
  }
  mesh.triangles.resize(triangles);
  mesh.edge_boundary.resize(triangles);
  std::vector<std::array<int32_t, 3>> neighbours(triangles);
  std::vector<std::array<double, 3>> lengths(triangles);
  for (uint64_t t = 0; t < triangles; ++t) {
    for (int32_t& v : mesh.triangles[t]) v = r.i32("triangle");
    for (int32_t& b : mesh.edge_boundary[t]) b = r.i32("edge boundary");
    for (int32_t& n : neighbours[t]) n = r.i32("neighbour");
    for (double& l : lengths[t]) l = r.f64("edge length");
  }
  if (smooth) {
    mesh.normals.resize(vertices);
    mesh.jacobians.resize(vertices);
    for (uint64_t v = 0; v < vertices; ++v) {
      for (double& c : mesh.normals[v]) c = r.f64("vertex normal");
      for (Vec3& column : mesh.jacobians[v])
        for (double& c : column) c = r.f64("vertex Jacobian");
    }
    validate_smooth_surface(mesh, path, "corrupt 2D .bases file");
  }
  // The checks catch bad indices, non-manifold or flipped triangles and missing boundary ids;
  // then the stored walk data must be what the mesh gives.
  const Check2DReport report = check_space_mesh_2d(mesh);
  for (const Check2DItem& item : report.items)
    if (!item.passed)
      throw Error(path + ": corrupt 2D .bases file (" + item.name + ": " + item.detail + ")");
  for (const auto& ids : mesh.edge_boundary)
    for (const int32_t b : ids)
      if (b >= static_cast<int32_t>(mesh.boundary_names.size()))
        throw Error(path + ": corrupt 2D .bases file (boundary id " + std::to_string(b) + " of " +
                    std::to_string(mesh.boundary_names.size()) + " names)");
  const auto expected = triangle_neighbours_2d(mesh);
  for (uint64_t t = 0; t < triangles; ++t) {
    if (neighbours[t] != expected[t])
      throw Error(path + ": corrupt 2D .bases file (triangle " + std::to_string(t) +
                  "'s neighbours are not those of its edges)");
    if (lengths[t] != edge_lengths(mesh, t))
      throw Error(path + ": corrupt 2D .bases file (triangle " + std::to_string(t) +
                  "'s edge lengths are not those of its vertices)");
  }
  return mesh;
}

}  // namespace spacemesh
