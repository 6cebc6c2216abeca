// Surface import and export through OpenMesh.
#include "spacemesh/io/surface_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh reports problems on omerr(); collect them for the message instead of printing. Its
// stream allocates a target on every connect() and never frees it on disconnect()
// (OpenMesh/Core/System/mostream.hh), so instead of reconnecting per call, which leaked two
// targets per surface read, one capture buffer replaces std::cerr once for the whole process. A
// mutex keeps concurrent reads from sharing it.
class OpenMeshMessages {
 public:
  OpenMeshMessages() : lock_(mutex()) {
    buffer().str("");
    omlog().disable();
  }
  ~OpenMeshMessages() { omlog().enable(); }
  std::string text() const { return buffer().str(); }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  // Never destroyed: OpenMesh's global stream keeps a reference to it until exit.
  static std::ostringstream& buffer() {
    static std::ostringstream* const captured = [] {
      auto* b = new std::ostringstream;
      omerr().disconnect(std::cerr);
      omerr().connect(*b);
      return b;
    }();
    return *captured;
  }
  std::lock_guard<std::mutex> lock_;
};

// OpenMesh's PLY reader loops forever, printing to omerr, on some malformed headers (tests/fuzz
// found "element ve z"), so the header is checked here first: every line up to end_header must be
// one that the PLY format defines, with its counts as numbers.
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& why) {
    throw Error(path + ": malformed PLY header, line " + std::to_string(number) + " ('" +
                line.substr(0, 60) + "'): " + why);
  };
  // Enough data must follow the header: OpenMesh also loops forever when the file ends before
  // the elements it announced (tests/fuzz). Counted per element as lines (ascii) or as the
  // smallest number of bytes its properties can take (binary).
  std::string format;
  uint64_t records = 0, min_bytes = 0, element_count = 0, element_bytes = 0;
  bool seen_element = false;
  auto type_size = [](const std::string& t) -> uint64_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "double" || t == "float64") return 8;
    return 4;
  };
  struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<bool> lists;  // per property: a list (count, then values) or one value
  };
  std::vector<PlyElement> elements;
  uint64_t vertex_count = 0;
  auto close_element = [&] {
    records += element_count;
    min_bytes += element_count * element_bytes;
    element_count = element_bytes = 0;
  };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (number == 1) {
      if (line != "ply") fail("the first line must be 'ply'");
      continue;
    }
    if (w.empty()) fail("empty line");
    if (w[0] == "end_header") {
      close_element();
      if (format == "ascii") {
        // OpenMesh's ascii reader also runs away on malformed element lines (tests/fuzz: a face
        // with a negative count), so each line must hold exactly its properties: numbers, lists
        // as a count and that many numbers, face lists as indices of existing vertices.
        for (const PlyElement& e : elements)
          for (uint64_t n = 0; n < e.count; ++n) {
            std::vector<std::string> d;
            do {
              if (!std::getline(in, line))
                fail("the file ends inside element '" + e.name + "' (" + std::to_string(n) +
                     " of " + std::to_string(e.count) + " lines)");
              ++number;
              std::istringstream data(line);
              d.clear();
              for (std::string word; data >> word;) d.push_back(word);
            } while (d.empty());
            size_t at = 0;
            auto value = [&](double lo, double hi) {
              if (at >= d.size()) fail("too few values for element '" + e.name + "'");
              const std::string& word = d[at++];
              char* end = nullptr;
              const double v = std::strtod(word.c_str(), &end);
              if (end == word.c_str() || end != word.c_str() + word.size() || !std::isfinite(v) ||
                  v < lo || v > hi)
                fail("'" + word + "' is not a number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
              return v;
            };
            for (bool list : e.lists) {
              if (!list) {
                value(-1e300, 1e300);
                continue;
              }
              const double corners = value(0, 1000);
              for (int k = 0; k < static_cast<int>(corners); ++k)
                if (e.name == "face")
                  value(0, static_cast<double>(vertex_count) - 1);
                else
                  value(-1e300, 1e300);
            }
            if (at != d.size()) fail("more values than element '" + e.name + "' has properties");
          }
      } else {
        const std::streamoff here = in.tellg();
        in.seekg(0, std::ios::end);
        const uint64_t left = static_cast<uint64_t>(in.tellg() - here);
        if (left < min_bytes)
          fail("the header announces at least " + std::to_string(min_bytes) +
               " bytes of elements, the file has " + std::to_string(left));
      }
      return;
    }
    if (w[0] == "format" && w.size() == 3) format = w[1];
    if (w[0] == "element" && w.size() == 3) {
      close_element();
      element_count = std::strtoull(w[2].c_str(), nullptr, 10);
      elements.push_back({w[1], element_count, {}});
      if (w[1] == "vertex") vertex_count = element_count;
    }
    if (w[0] == "property" && !elements.empty()) elements.back().lists.push_back(w.size() == 5);
    // OpenMesh's PLY reader dereferences a missing element for a property before any element
    // (tests/fuzz: SEGV in _PLYReader_::can_u_read).
    if (w[0] == "property" && !seen_element) fail("a property before any element");
    if (w[0] == "element") seen_element = true;
    if (w[0] == "property" && w.size() == 3) element_bytes += type_size(w[1]);
    if (w[0] == "property" && w.size() == 5) element_bytes += type_size(w[2]);
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    for (char c : line)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
        fail("the header must be printable ASCII");
    static const std::set<std::string> kTypes = {
        "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
        "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
    const bool count = w.size() == 3 && w[2].size() <= 9 &&
                       w[2].find_first_not_of("0123456789") == std::string::npos;
    if (w[0] == "format" && w.size() == 3 && w[2] == "1.0" &&
        (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian"))
      continue;
    if (w[0] == "element" && count) continue;
    if (w[0] == "property" && w.size() == 3 && kTypes.count(w[1])) continue;
    if (w[0] == "property" && w.size() == 5 && w[1] == "list" && kTypes.count(w[2]) &&
        kTypes.count(w[3]))
      continue;
    fail("expected format, element NAME COUNT, property TYPE NAME, comment or end_header");
  }
  fail("no end_header");
}

// OpenMesh's ASCII OFF reader never returns on some truncated face lines (tests/fuzz found
// "3 0" with the indices missing), misreads comment lines before the header, reads no COFF or
// NOFF colours and normals in the layouts other writers use, and refuses polygons it cannot add.
// So OFF files are read here and handed to OpenMesh as plain triangulated OFF text: the header
// (OFF, COFF, NOFF or CNOFF, after any '#' comment lines), the three counts, one line per vertex
// of three finite coordinates (then the normal and/or colour the header announces, which are
// dropped), then one line per face holding its vertex count (>= 3) and that many indices into the
// vertices (an RGB/RGBA colour may follow). Polygons are split into a fan of triangles around
// their first vertex (exact for the convex planar faces that OFF writers emit).
std::string plain_triangle_off(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& why) {
    throw Error(path + ": malformed OFF file, line " + std::to_string(number) + " ('" +
                line.substr(0, 60) + "'): " + why);
  };
  // The next line that is neither empty nor a comment, split into words.
  auto next = [&](std::vector<std::string>& w) {
    while (std::getline(in, line)) {
      ++number;
      for (char c : line)
        if (static_cast<unsigned char>(c) < 32 && c != '\t' && c != '\r')
          fail("an ASCII OFF file holds no control characters");
      w.clear();
      std::istringstream words(line.substr(0, line.find('#')));
      for (std::string word; words >> word;) w.push_back(word);
      if (!w.empty()) return true;
    }
    return false;
  };
  auto integer = [&](const std::string& word, long long lo, long long hi) {
    char* end = nullptr;
    const long long v = std::strtoll(word.c_str(), &end, 10);
    if (end == word.c_str() || end != word.c_str() + word.size() || v < lo || v > hi)
      fail("'" + word + "' is not an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
    return v;
  };
  auto finite = [&](const std::string& word) {
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    return end != word.c_str() && end == word.c_str() + word.size() && std::isfinite(x);
  };
  std::vector<std::string> w;
  static const std::set<std::string> kHeaders = {"OFF", "COFF", "NOFF", "CNOFF"};
  if (!next(w) || !kHeaders.count(w[0]))
    fail("only ASCII OFF, COFF, NOFF or CNOFF (the first word) is supported");
  const bool normals = w[0].find('N') != std::string::npos;
  const bool colours = w[0][0] == 'C';
  // Counts beside the header are refused as they were when OpenMesh read the file itself, which
  // skipped them (tests/fuzz: "OFF 01 0" and "OFF\r8 12 0").
  if (w.size() != 1)
    fail("'" + w[0] + "' must stand alone on its line, with the counts on the next");
  if (!next(w)) fail("missing the vertex, face and edge counts");
  if (w.size() != 3) fail("expected exactly the vertex, face and edge counts");
  const long long vertices = integer(w[0], 0, 100000000);
  const long long faces = integer(w[1], 0, 100000000);
  integer(w[2], 0, 300000000);
  std::ostringstream off;
  off << "OFF\n";
  std::ostringstream body;
  const size_t base_words = normals ? 6 : 3;
  for (long long v = 0; v < vertices; ++v) {
    if (!next(w))
      fail("the file ends after " + std::to_string(v) + " of " + std::to_string(vertices) +
           " vertices");
    const bool size_ok = colours ? (w.size() == base_words + 3 || w.size() == base_words + 4)
                                 : w.size() == base_words;
    if (!size_ok)
      fail(std::string("a vertex line of ") + (colours ? "C" : "") + (normals ? "N" : "") +
           "OFF holds " + std::to_string(base_words) +
           (normals ? " numbers (point, normal)" : " coordinates") +
           (colours ? " and an RGB or RGBA colour" : "") + ", not " + std::to_string(w.size()) +
           " words");
    for (size_t c = 0; c < w.size(); ++c)
      if (!finite(w[c]))
        fail("vertex " + std::to_string(v) + " has " + (c < 3 ? "a coordinate" : "a value") + " '" +
             w[c] + "' that is not a finite number");
    body << w[0] << ' ' << w[1] << ' ' << w[2] << '\n';
  }
  long long triangles = 0;
  for (long long f = 0; f < faces; ++f) {
    if (!next(w))
      fail("the file ends after " + std::to_string(f) + " of " + std::to_string(faces) + " faces");
    const long long corners = integer(w[0], 3, 1000);
    const long long extra = static_cast<long long>(w.size()) - corners - 1;
    if (extra < 0)
      fail("face " + std::to_string(f) + " lists fewer than its " + std::to_string(corners) +
           " vertices");
    if (extra != 0 && extra != 3 && extra != 4)
      fail("face " + std::to_string(f) + " has " + std::to_string(extra) +
           " words after its vertices (only an RGB or RGBA colour may follow)");
    for (long long k = 1; k <= corners; ++k) integer(w[k], 0, vertices - 1);
    for (long long k = 2; k < corners; ++k, ++triangles)
      body << "3 " << w[1] << ' ' << w[k] << ' ' << w[k + 1] << '\n';
  }
  off << vertices << ' ' << triangles << " 0\n" << body.str();
  return off.str();
}

// OpenMesh's OBJ reader aborts the process (an assertion) on a face without usable vertices
// (tests/fuzz), so faces are checked here first: at least three references, each a vertex index
// (1-based, or negative and relative) that exists where the face is read.
void check_obj_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  long long number = 0, vertices = 0;
  while (std::getline(in, line)) {
    ++number;
    for (char c : line)
      if (static_cast<unsigned char>(c) < 32 && c != '\t' && c != '\r')
        throw Error(path + ": malformed OBJ file, line " + std::to_string(number) +
                    ": an OBJ file holds no control characters");
    std::istringstream words(line.substr(0, line.find('#')));
    std::string keyword;
    if (!(words >> keyword)) continue;
    if (keyword == "v") ++vertices;
    if (keyword != "f") continue;
    int corners = 0;
    for (std::string ref; words >> ref; ++corners) {
      char* end = nullptr;
      const long long index = std::strtoll(ref.c_str(), &end, 10);
      const bool ok = end != ref.c_str() && (end == ref.c_str() + ref.size() || *end == '/') &&
                      index != 0 && (index > 0 ? index <= vertices : -index <= vertices);
      if (!ok)
        throw Error(path + ": malformed OBJ face, line " + std::to_string(number) + ": '" +
                    ref.substr(0, 40) + "' is not one of the " + std::to_string(vertices) +
                    " vertices read so far");
    }
    if (corners < 3)
      throw Error(path + ": malformed OBJ face, line " + std::to_string(number) + ": " +
                  std::to_string(corners) + " vertices (at least 3)");
  }
}

}  // namespace

// Disconnecting std::cerr from omerr() above drops OpenMesh's own target for it without freeing
// it (16 bytes, once per process). LeakSanitizer would fail every sanitized run that reads a
// surface, so this file, which causes it, tells LSan to ignore exactly that library's leaks.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SPACEMESH_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(SPACEMESH_ASAN)
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOpenMeshCore\n";
}
#endif

TriangleSurface read_surface(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such surface file");
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == ".ply" || extension == ".PLY") check_ply_header(path);
  const bool off = extension == ".off" || extension == ".OFF";
  const std::string off_text = off ? plain_triangle_off(path) : std::string();
  if (extension == ".obj" || extension == ".OBJ") check_obj_file(path);
  Mesh mesh;
  mesh.request_face_status();
  mesh.request_edge_status();
  mesh.request_vertex_status();
  OpenMeshMessages messages;
  OpenMesh::IO::Options options;
  std::istringstream off_stream(off_text);
  const bool read = off ? OpenMesh::IO::read_mesh(mesh, off_stream, ".off", options)
                        : OpenMesh::IO::read_mesh(mesh, path, options);
  if (!read) {
    std::string why = messages.text();
    throw Error(path + ": OpenMesh could not read the surface (supported: OFF, OBJ, STL, PLY)" +
                (why.empty() ? std::string() : ": " + why));
  }
  TriangleSurface s;
  s.source = path;
  s.vertices.reserve(mesh.n_vertices());
  for (const auto v : mesh.vertices()) {
    const auto p = mesh.point(v);
    s.vertices.push_back({p[0], p[1], p[2]});
  }
  std::vector<int32_t> non_manifold;
  for (const auto f : mesh.faces()) {
    if (mesh.status(f).fixed_nonmanifold()) non_manifold.push_back(f.idx());
    Tri t{};
    int k = 0;
    for (const auto v : mesh.fv_range(f)) {
      if (k < 3) t[k] = v.idx();
      ++k;
    }
    s.faces.push_back(t);
  }
  for (size_t v = 0; v < s.vertices.size(); ++v)
    for (double c : s.vertices[v])
      if (!std::isfinite(c))
        throw Error(path + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
  // OpenMesh drops a face it cannot add (a bad vertex index, a malformed line) with only a message
  // on omerr; the surface is then not the one in the file. Complex (non-manifold) faces are kept
  // and flagged, and reported by face id below.
  const std::string complaints = messages.text();
  if (!complaints.empty() && non_manifold.empty()) {
    const std::string first = complaints.substr(0, complaints.find('\n'));
    size_t lines = 0;
    for (char c : complaints) lines += c == '\n';
    throw Error(path + ": OpenMesh could not read the surface as written (" +
                std::to_string(s.faces.size()) + " faces kept): " + first +
                (lines > 1 ? " (" + std::to_string(lines) + " messages)" : ""));
  }
  if (!non_manifold.empty()) {
    std::ostringstream msg;
    msg << path << ": the surface is non-manifold; faces on complex edges or vertices:";
    for (size_t i = 0; i < non_manifold.size() && i < 10; ++i) msg << " " << non_manifold[i];
    if (non_manifold.size() > 10) msg << " ... (" << non_manifold.size() << " in all)";
    throw Error(msg.str());
  }
  if (s.faces.empty())
    throw Error(path + ": the surface has no faces (" + std::to_string(s.vertices.size()) +
                " vertices)");
  return s;
}

void write_surface(const TriangleSurface& surface, const std::string& path) {
  Mesh mesh;
  std::vector<Mesh::VertexHandle> handles;
  for (const Vec3& p : surface.vertices) handles.push_back(mesh.add_vertex({p[0], p[1], p[2]}));
  for (const Tri& f : surface.faces) mesh.add_face(handles[f[0]], handles[f[1]], handles[f[2]]);
  AtomicOutput out(path);
  OpenMeshMessages messages;
  if (!OpenMesh::IO::write_mesh(mesh, out.temp_path()))
    throw Error(path + ": OpenMesh could not write the surface: " + messages.text());
  out.commit();
}

}  // namespace spacemesh
