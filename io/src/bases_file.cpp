// The .bases file: see docs/bases_format.md. Every multi-byte value is encoded little-endian
// explicitly, so files are portable whatever the host byte order.
#include "spacemesh/io/bases_file.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/util/content_hash.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

constexpr char kMagic[8] = {'S', 'M', 'B', 'A', 'S', 'E', 'S', '\0'};
// Version 2 adds the per-vertex smooth data (sections 8 and 9, flagged in the header); version 1
// files, without it, still load.
constexpr uint32_t kVersion = 2;
constexpr uint32_t kOldestVersion = 1;
constexpr uint64_t kFlagVertexNormals = 1;
constexpr uint64_t kFlagVertexJacobians = 2;
// An intrinsic (edge-length) mesh: the embedding section is present but empty, and the frames
// are checked against each other instead of against R^4 positions.
constexpr uint64_t kFlagNoEmbedding = 8;
constexpr size_t kHeaderSize = 64;
constexpr size_t kSectionEntrySize = 24;
constexpr size_t kTrailerSize = 8;
constexpr uint32_t kMaxSections = 64;

enum SectionId : uint32_t {
  kSectionBases = 1,
  kSectionTets = 2,
  kSectionFaceBoundary = 3,
  kSectionChart = 4,
  kSectionEmbedding = 5,
  kSectionBoundaryNames = 6,
  kSectionMetadata = 7,
  kSectionVertexNormals = 8,
  kSectionVertexJacobians = 9,
  // Optional (readers before it skip it): per vertex, its gluing representative
  // (PackedMesh::glued_vertex); present only for glued meshes.
  kSectionGluedVertices = 11,
};

constexpr size_t kBaseRecordSize = 6 * 8 + 4 * 4;

bool host_is_little_endian() {
  const uint32_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

class ByteWriter {
 public:
  void reserve(size_t bytes) { bytes_.reserve(bytes); }
  // An array of records made only of little-endian fixed-width fields without padding (checked
  // by the callers' static_asserts): on a little-endian host its memory is already the file's
  // encoding, so it is copied whole; elsewhere `encode` writes each record field by field.
  template <typename T, typename Encode>
  void records(const std::vector<T>& items, const Encode& encode) {
    if (host_is_little_endian()) {
      const size_t at = bytes_.size();
      bytes_.resize(at + items.size() * sizeof(T));
      if (!items.empty()) std::memcpy(&bytes_[at], items.data(), items.size() * sizeof(T));
    } else {
      for (const T& item : items) encode(*this, item);
    }
  }
  void u32(uint32_t x) {
    for (int n = 0; n < 4; ++n) bytes_.push_back(static_cast<char>((x >> (8 * n)) & 0xff));
  }
  void u64(uint64_t x) {
    for (int n = 0; n < 8; ++n) bytes_.push_back(static_cast<char>((x >> (8 * n)) & 0xff));
  }
  void i32(int32_t x) { u32(static_cast<uint32_t>(x)); }
  void f64(double x) {
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    u64(bits);
  }
  void raw(const std::string& s) { bytes_ += s; }
  void align8() {
    while (bytes_.size() % 8) bytes_.push_back('\0');
  }
  size_t size() const { return bytes_.size(); }
  std::string& bytes() { return bytes_; }
  void patch_u64(size_t at, uint64_t x) {
    for (int n = 0; n < 8; ++n) bytes_[at + n] = static_cast<char>((x >> (8 * n)) & 0xff);
  }

 private:
  std::string bytes_;
};

// Reads little-endian values from a range already checked to lie inside the file.
class ByteReader {
 public:
  ByteReader(const std::string& bytes, size_t offset) : bytes_(bytes), at_(offset) {}
  uint32_t u32() {
    uint32_t x = 0;
    for (int n = 0; n < 4; ++n) x |= static_cast<uint32_t>(byte(at_ + n)) << (8 * n);
    at_ += 4;
    return x;
  }
  uint64_t u64() {
    uint64_t x = 0;
    for (int n = 0; n < 8; ++n) x |= static_cast<uint64_t>(byte(at_ + n)) << (8 * n);
    at_ += 8;
    return x;
  }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  double f64() {
    const uint64_t bits = u64();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  size_t position() const { return at_; }
  void skip(size_t count) { at_ += count; }

 private:
  unsigned char byte(size_t at) const { return static_cast<unsigned char>(bytes_[at]); }
  const std::string& bytes_;
  size_t at_;
};

struct Section {
  uint32_t id = 0;
  uint32_t element_size = 0;
  uint64_t offset = 0;
  uint64_t size = 0;
};

std::string encode_strings(const std::vector<std::string>& strings) {
  ByteWriter w;
  w.u32(static_cast<uint32_t>(strings.size()));
  for (const std::string& s : strings) {
    w.u32(static_cast<uint32_t>(s.size()));
    w.raw(s);
  }
  return w.bytes();
}

}  // namespace

void write_bases_file(const PackedMesh& packed, const std::string& path) {
  write_bases_file(packed, path, {});
}

void write_bases_file(const PackedMesh& packed, const std::string& path,
                      const LoadProgress& progress) {
  auto report = [&](const char* stage, double fraction) {
    if (progress) progress(stage, fraction);
  };
  report("validating", -1);
  validate_packed_mesh(packed, path);
  // The encoded size, so that encoding can tell its fraction section by section.
  const double expected =
      static_cast<double>(packed.bases.size() * kBaseRecordSize + packed.tets.size() * 16 +
                          packed.face_boundary.size() * 4 + packed.chart.size() * 24 +
                          packed.embedding.size() * 32 + packed.vertex_normals.size() * 32 +
                          packed.vertex_jacobians.size() * 96) +
      1;
  double encoded = 0;
  report("encoding", 0);
  std::vector<std::pair<Section, std::string>> sections;
  auto add = [&](uint32_t id, uint32_t element_size, std::string payload) {
    Section s;
    s.id = id;
    s.element_size = element_size;
    s.size = payload.size();
    encoded += static_cast<double>(payload.size());
    sections.emplace_back(s, std::move(payload));
    report("encoding", std::min(1.0, encoded / expected));
  };
  // The in-memory records are exactly the file's records (no padding), so on little-endian
  // hosts they are copied whole: byte-at-a-time encoding dominated writing large meshes.
  static_assert(sizeof(PackedBase) == kBaseRecordSize, "PackedBase is the .bases record");
  static_assert(sizeof(Tet) == 16 && sizeof(Vec3) == 24 && sizeof(Vec4) == 32, "packed records");
  {
    ByteWriter w;
    w.records(packed.bases, [](ByteWriter& out, const PackedBase& b) {
      for (double x : {b.d, b.g, b.h, b.i, b.j, b.k}) out.f64(x);
      for (int32_t x : {b.next, b.prev, b.pair, b.cpair}) out.i32(x);
    });
    add(kSectionBases, kBaseRecordSize, std::move(w.bytes()));
  }
  {
    ByteWriter w;
    w.records(packed.tets, [](ByteWriter& out, const Tet& t) {
      for (int32_t x : t) out.i32(x);
    });
    add(kSectionTets, 16, std::move(w.bytes()));
  }
  {
    ByteWriter w;
    w.records(packed.face_boundary, [](ByteWriter& out, int32_t x) { out.i32(x); });
    add(kSectionFaceBoundary, 4, std::move(w.bytes()));
  }
  {
    ByteWriter w;
    w.records(packed.chart, [](ByteWriter& out, const Vec3& p) {
      for (double x : p) out.f64(x);
    });
    add(kSectionChart, 24, std::move(w.bytes()));
  }
  {
    ByteWriter w;
    w.records(packed.embedding, [](ByteWriter& out, const Vec4& p) {
      for (double x : p) out.f64(x);
    });
    add(kSectionEmbedding, 32, std::move(w.bytes()));
  }
  add(kSectionBoundaryNames, 1, encode_strings(packed.boundary_names));
  add(kSectionMetadata, 1, encode_strings({"space=" + packed.space}));
  static_assert(sizeof(std::array<Vec4, 3>) == 96, "Jacobian record");
  uint64_t flags = packed.has_embedding() ? 0 : kFlagNoEmbedding;
  if (!packed.vertex_normals.empty()) {
    ByteWriter w;
    w.records(packed.vertex_normals, [](ByteWriter& out, const Vec4& n) {
      for (double x : n) out.f64(x);
    });
    add(kSectionVertexNormals, 32, std::move(w.bytes()));
    flags |= kFlagVertexNormals;
  }
  if (!packed.vertex_jacobians.empty()) {
    ByteWriter w;
    w.records(packed.vertex_jacobians, [](ByteWriter& out, const std::array<Vec4, 3>& j) {
      for (const Vec4& column : j)
        for (double x : column) out.f64(x);
    });
    add(kSectionVertexJacobians, 96, std::move(w.bytes()));
    flags |= kFlagVertexJacobians;
  }
  if (!packed.glued_vertex.empty()) {
    ByteWriter w;
    w.records(packed.glued_vertex, [](ByteWriter& out, int32_t x) { out.i32(x); });
    add(kSectionGluedVertices, 4, std::move(w.bytes()));
  }

  report("assembling", -1);
  ByteWriter out;
  size_t total = kHeaderSize + kSectionEntrySize * sections.size() + kTrailerSize;
  for (const auto& section : sections) total += section.second.size() + 8;
  out.reserve(total);
  out.raw(std::string(kMagic, sizeof kMagic));
  out.u32(kVersion);
  out.u32(static_cast<uint32_t>(sections.size()));
  out.u64(packed.tets.size());
  out.u64(packed.chart.size());
  out.u64(packed.boundary_names.size());
  const size_t file_size_at = out.size();
  out.u64(0);  // file size, patched below
  out.u64(flags);
  out.u64(0);  // reserved
  uint64_t offset = kHeaderSize + kSectionEntrySize * sections.size();
  for (auto& [section, payload] : sections) {
    offset = (offset + 7) / 8 * 8;
    section.offset = offset;
    offset += payload.size();
    out.u32(section.id);
    out.u32(section.element_size);
    out.u64(section.offset);
    out.u64(section.size);
  }
  for (const auto& [section, payload] : sections) {
    out.align8();
    out.raw(payload);
  }
  out.patch_u64(file_size_at, out.size() + kTrailerSize);
  report("checksumming", -1);
  out.u64(fnv1a64(out.bytes().data(), out.size()));
  report("writing", 0);
  write_file_atomically(path, out.bytes(), [&](double fraction) { report("writing", fraction); });
}

void write_bases_file(const SpaceMesh& mesh, const std::string& path) {
  write_bases_file(pack_bases(mesh), path);
}

bool is_bases_3d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof kMagic] = {};
  return in.read(magic, sizeof magic) && std::memcmp(magic, kMagic, sizeof magic) == 0;
}

PackedMesh read_bases_file(const std::string& path) {
  return read_bases_file(path, {});
}

PackedMesh read_bases_file(const std::string& path, const LoadProgress& progress) {
  auto report = [&](const char* stage, double fraction) {
    if (progress) progress(stage, fraction);
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the .bases file");
  // Read in blocks of known size (a .bases file can be a gigabyte), so that progress can be told.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0 || !in) throw Error(path + ": cannot tell the size of the .bases file");
  std::string bytes(static_cast<size_t>(size), '\0');
  constexpr size_t kBlock = size_t{16} << 20;
  for (size_t at = 0; at < bytes.size(); at += kBlock) {
    report("reading", static_cast<double>(at) / static_cast<double>(bytes.size()));
    const size_t n = std::min(kBlock, bytes.size() - at);
    in.read(&bytes[at], static_cast<std::streamsize>(n));
    if (static_cast<size_t>(in.gcount()) != n) throw Error(path + ": read error");
  }
  report("reading", 1);
  report("validating", -1);
  auto fail = [&](const std::string& what) { throw Error(path + ": " + what); };

  // A 2D .bases file (its own format and magic) is named as such, before its size is judged.
  if (starts_with_bases_2d_magic(bytes))
    fail(
        "is a 2D .bases file (spacemesh generate --dim 2 ... --bases: triangles embedded in R^3), "
        "but this command takes a 3D space-mesh");
  if (bytes.size() < kHeaderSize + kTrailerSize)
    fail("too short for a .bases file (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail("not a .bases file (bad magic number)");
  ByteReader header(bytes, sizeof kMagic);
  const uint32_t version = header.u32();
  if (version < kOldestVersion || version > kVersion)
    fail("unsupported .bases version " + std::to_string(version) + " (this build reads " +
         std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) + ")");
  const uint32_t section_count = header.u32();
  const uint64_t tet_count = header.u64();
  const uint64_t vertex_count = header.u64();
  const uint64_t name_count = header.u64();
  const uint64_t file_size = header.u64();
  // Version 1 wrote zeros here; version 2 flags the optional smooth-data sections.
  const uint64_t flags = version >= 2 ? header.u64() : 0;
  if (file_size != bytes.size())
    fail("header says " + std::to_string(file_size) + " bytes but the file has " +
         std::to_string(bytes.size()) + " (truncated or extended)");
  const uint64_t stored_checksum = ByteReader(bytes, bytes.size() - kTrailerSize).u64();
  if (fnv1a64(bytes.data(), bytes.size() - kTrailerSize) != stored_checksum)
    fail("checksum mismatch: the file is corrupt");
  if (flags & ~(kFlagVertexNormals | kFlagVertexJacobians | kFlagNoEmbedding))
    fail("unknown flags " + std::to_string(flags) +
         " in the header (this build knows 1: vertex "
         "normals, 2: vertex Jacobians, 8: no embedding)");
  if (section_count > kMaxSections)
    fail("implausible section count " + std::to_string(section_count));
  const uint64_t table_end = kHeaderSize + kSectionEntrySize * uint64_t{section_count};
  const uint64_t payload_end = bytes.size() - kTrailerSize;
  if (table_end > payload_end) fail("section table runs past the end of the file");

  std::vector<Section> table(section_count);
  ByteReader table_reader(bytes, kHeaderSize);
  for (Section& s : table) {
    s.id = table_reader.u32();
    s.element_size = table_reader.u32();
    s.offset = table_reader.u64();
    s.size = table_reader.u64();
    if (s.offset < table_end || s.offset > payload_end || s.size > payload_end - s.offset)
      fail("section " + std::to_string(s.id) + " lies outside the file");
  }
  auto find = [&](uint32_t id, uint32_t element_size, uint64_t expected_count,
                  const char* name) -> const Section& {
    for (const Section& s : table) {
      if (s.id != id) continue;
      if (s.element_size != element_size)
        fail(std::string("section ") + name + " has element size " +
             std::to_string(s.element_size) + ", expected " + std::to_string(element_size));
      // Checked before any allocation, so a wrong count cannot make us allocate or read wildly.
      if (expected_count != UINT64_MAX && s.size != expected_count * element_size)
        fail(std::string("section ") + name + " has " + std::to_string(s.size) +
             " bytes, expected " + std::to_string(expected_count * element_size));
      return s;
    }
    throw Error(path + ": missing section " + name);
  };
  if (tet_count > payload_end / (kBaseRecordSize * kBasesPerTet) || vertex_count > payload_end / 24)
    fail("counts in the header do not fit in the file");

  // As in the writer: on a little-endian host the section bytes are the records themselves.
  auto read_records = [&](const Section& s, auto& items, const auto& decode) {
    if (host_is_little_endian()) {
      if (!items.empty())
        std::memcpy(items.data(), bytes.data() + s.offset, items.size() * sizeof(items[0]));
      return;
    }
    ByteReader r(bytes, s.offset);
    for (auto& item : items) decode(r, item);
  };
  PackedMesh packed;
  packed.bases.resize(tet_count * kBasesPerTet);
  read_records(find(kSectionBases, kBaseRecordSize, tet_count * kBasesPerTet, "bases"),
               packed.bases, [](ByteReader& r, PackedBase& b) {
                 b.d = r.f64();
                 b.g = r.f64();
                 b.h = r.f64();
                 b.i = r.f64();
                 b.j = r.f64();
                 b.k = r.f64();
                 b.next = r.i32();
                 b.prev = r.i32();
                 b.pair = r.i32();
                 b.cpair = r.i32();
               });
  packed.tets.resize(tet_count);
  read_records(find(kSectionTets, 16, tet_count, "tets"), packed.tets, [](ByteReader& r, Tet& t) {
    for (int32_t& x : t) x = r.i32();
  });
  packed.face_boundary.resize(tet_count * 4);
  read_records(find(kSectionFaceBoundary, 4, tet_count * 4, "face_boundary"), packed.face_boundary,
               [](ByteReader& r, int32_t& x) { x = r.i32(); });
  packed.chart.resize(vertex_count);
  read_records(find(kSectionChart, 24, vertex_count, "chart"), packed.chart,
               [](ByteReader& r, Vec3& p) {
                 for (double& x : p) x = r.f64();
               });
  const uint64_t embedded_count = (flags & kFlagNoEmbedding) ? 0 : vertex_count;
  packed.embedding.resize(embedded_count);
  read_records(find(kSectionEmbedding, 32, embedded_count, "embedding"), packed.embedding,
               [](ByteReader& r, Vec4& p) {
                 for (double& x : p) x = r.f64();
               });
  auto read_strings = [&](const Section& s, const char* name) {
    std::vector<std::string> strings;
    ByteReader r(bytes, s.offset);
    const uint64_t end = s.offset + s.size;
    if (s.size < 4) fail(std::string("section ") + name + " is too short");
    const uint32_t count = r.u32();
    if (count > s.size / 4) fail(std::string("section ") + name + " has an implausible count");
    for (uint32_t n = 0; n < count; ++n) {
      if (end - r.position() < 4) fail(std::string("section ") + name + " is truncated");
      const uint32_t length = r.u32();
      if (length > end - r.position()) fail(std::string("section ") + name + " is truncated");
      strings.emplace_back(bytes.substr(r.position(), length));
      r.skip(length);
    }
    return strings;
  };
  packed.boundary_names =
      read_strings(find(kSectionBoundaryNames, 1, UINT64_MAX, "boundary_names"), "boundary_names");
  if (packed.boundary_names.size() != name_count)
    fail("header says " + std::to_string(name_count) + " boundary names, section has " +
         std::to_string(packed.boundary_names.size()));
  auto flagged_section = [&](uint64_t flag, uint32_t id, const char* name) {
    const bool present =
        std::any_of(table.begin(), table.end(), [&](const Section& s) { return s.id == id; });
    if (present != ((flags & flag) != 0))
      fail(std::string("section ") + name +
           (present ? " is present but not flagged in the header"
                    : " is flagged in the header but missing"));
    return present;
  };
  if (flagged_section(kFlagVertexNormals, kSectionVertexNormals, "vertex_normals")) {
    packed.vertex_normals.resize(vertex_count);
    read_records(find(kSectionVertexNormals, 32, vertex_count, "vertex_normals"),
                 packed.vertex_normals, [](ByteReader& r, Vec4& n) {
                   for (double& x : n) x = r.f64();
                 });
  }
  if (flagged_section(kFlagVertexJacobians, kSectionVertexJacobians, "vertex_jacobians")) {
    packed.vertex_jacobians.resize(vertex_count);
    read_records(find(kSectionVertexJacobians, 96, vertex_count, "vertex_jacobians"),
                 packed.vertex_jacobians, [](ByteReader& r, std::array<Vec4, 3>& j) {
                   for (Vec4& column : j)
                     for (double& x : column) x = r.f64();
                 });
  }
  if (std::any_of(table.begin(), table.end(),
                  [](const Section& s) { return s.id == kSectionGluedVertices; })) {
    packed.glued_vertex.resize(vertex_count);
    read_records(find(kSectionGluedVertices, 4, vertex_count, "glued_vertices"),
                 packed.glued_vertex, [](ByteReader& r, int32_t& x) { x = r.i32(); });
  }
  for (const Section& s : table) {
    if (s.id != kSectionMetadata) continue;
    for (const std::string& entry : read_strings(s, "metadata"))
      if (entry.rfind("space=", 0) == 0) packed.space = entry.substr(6);
  }
  validate_packed_mesh(packed, path);
  return packed;
}

SpaceMesh unpack_space_mesh(const PackedMesh& packed) {
  SpaceMesh mesh;
  mesh.chart = packed.chart;
  mesh.embedding = packed.embedding;
  // An intrinsic mesh's geometry is its frames' edge lengths.
  if (!packed.has_embedding()) {
    mesh.edge_lengths.resize(packed.tets.size());
    for (size_t t = 0; t < packed.tets.size(); ++t)
      mesh.edge_lengths[t] = packed_edge_lengths(packed, static_cast<int32_t>(t));
  }
  mesh.vertex_normals = packed.vertex_normals;
  mesh.vertex_jacobians = packed.vertex_jacobians;
  mesh.tets = packed.tets;
  mesh.boundary_names = packed.boundary_names;
  mesh.metadata.space = packed.space;
  mesh.glued_vertex = packed.glued_vertex;
  mesh.neighbors.assign(packed.tets.size(),
                        Tet{kNoNeighbor, kNoNeighbor, kNoNeighbor, kNoNeighbor});
  for (size_t t = 0; t < packed.tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      // Base 12t + 3f is the first half-edge of local face f; its cpair lies in the tet across.
      const int32_t cpair = packed.bases[kBasesPerTet * t + 3 * f].cpair;
      if (cpair >= 0) {
        mesh.neighbors[t][f] = cpair / kBasesPerTet;
        continue;
      }
      BoundaryFace face;
      for (int k = 0; k < 3; ++k) face.vertices[k] = packed.tets[t][kTetFaceVertices[f][k]];
      face.tet = static_cast<int32_t>(t);
      face.local_face = static_cast<int8_t>(f);
      face.boundary_id = packed.face_boundary[4 * t + f];
      mesh.boundary_faces.push_back(face);
    }
  return mesh;
}

namespace {

void require_checks_pass(const SpaceMesh& mesh, const std::string& path) {
  const CheckReport report = check_mesh(mesh);
  if (report.passed()) return;
  std::string failed;
  for (const CheckResult& r : report.results) {
    if (!r.applicable || r.passed()) continue;
    if (!failed.empty()) failed += "; ";
    failed += r.name + " (" + std::to_string(r.violations) + " violation" +
              (r.violations == 1 ? "" : "s");
    if (!r.first_offenders.empty()) {
      failed += ", first " +
                (r.offender_kind == "vertex" ? std::string("vertices") : r.offender_kind + "s");
      for (size_t n = 0; n < r.first_offenders.size() && n < 5; ++n)
        failed += (n ? ", " : " ") + std::to_string(r.first_offenders[n]);
    }
    if (!r.note.empty()) failed += ": " + r.note;
    failed += ")";
  }
  throw MeshCheckFailed(path + ": the mesh fails spacemesh's checks: " + failed);
}

}  // namespace

PackedMesh load_tracer_mesh(const std::string& path, const TracerMeshOptions& options) {
  auto ends_with = [&](const std::string& suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  // The packing and the file's own validation come first, so their (more specific) messages
  // win; the checks then catch what a readable mesh can still get wrong.
  auto report = [&](const char* stage, double fraction) {
    if (options.progress) options.progress(stage, fraction);
  };
  // A 2D .bases file is refused by name whatever it is called (its writer suggests .bases2d).
  if (is_bases_2d(path))
    throw Error(path +
                ": is a 2D .bases file (spacemesh generate --dim 2 ... --bases: triangles embedded "
                "in R^3), but this command takes a 3D space-mesh");
  if (ends_with(".bases")) {
    PackedMesh packed = read_bases_file(path, options.progress);
    if (options.check) {
      report("checking", -1);
      require_checks_pass(unpack_space_mesh(packed), path);
    }
    return packed;
  }
  if (ends_with(".vtu")) {
    const SpaceMesh mesh =
        read_vtu(path, [&](double fraction) { report("reading", std::min(fraction, 1.0)); });
    PackedMesh packed;
    report("packing", -1);
    try {
      packed = pack_bases(mesh);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
    if (options.check) {
      report("checking", -1);
      require_checks_pass(mesh, path);
    }
    return packed;
  }
  throw Error(path + ": unknown mesh file type (expected .bases or .vtu)");
}

}  // namespace spacemesh
