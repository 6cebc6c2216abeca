// Surface import and export through OpenMesh.
#include "spacemesh/io/surface_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <filesystem>
#include <sstream>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/meshing/error.h"

namespace spacemesh {

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh reports problems on omerr(); collect them for the message instead of printing.
class OpenMeshMessages {
 public:
  OpenMeshMessages() {
    omerr().disconnect(std::cerr);
    omerr().connect(buffer_);
    omlog().disable();
  }
  ~OpenMeshMessages() {
    omerr().disconnect(buffer_);
    omerr().connect(std::cerr);
    omlog().enable();
  }
  std::string text() const { return buffer_.str(); }

 private:
  std::ostringstream buffer_;
};

}  // namespace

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
  if (!non_manifold.empty()) {
    std::ostringstream msg;
    msg << path << ": the surface is non-manifold; faces on complex edges or vertices:";
    for (size_t i = 0; i < non_manifold.size() && i < 10; ++i) msg << " " << non_manifold[i];
    if (non_manifold.size() > 10) msg << " ... (" << non_manifold.size() << " in all)";
    throw Error(msg.str());
  }
  if (s.faces.empty()) throw Error(path + ": the surface has no faces");
  for (const Vec3& p : s.vertices)
    for (double c : p)
      if (!std::isfinite(c)) throw Error(path + ": a vertex has a non-finite coordinate");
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
