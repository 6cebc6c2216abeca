// Surface import and export through OpenMesh.
#include "spacemesh/io/surface_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/meshing/error.h"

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
extern "C" const char* __lsan_default_suppressions() { return "leak:libOpenMeshCore\n"; }
#endif

TriangleSurface read_surface(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such surface file");
  Mesh mesh;
  mesh.request_face_status();
  mesh.request_edge_status();
  mesh.request_vertex_status();
  OpenMeshMessages messages;
  OpenMesh::IO::Options options;
  if (!OpenMesh::IO::read_mesh(mesh, path, options)) {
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
