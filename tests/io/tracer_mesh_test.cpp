// Loading a mesh for the tracer: progress is told per stage, and with checks on, the .bases
// file is checked as the space-mesh it was packed from (unpack_space_mesh).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh {
namespace {

namespace fs = std::filesystem;

SpaceMesh flat_box() {
  SpaceSpec spec;
  spec.space = "flat";
  spec.resolution.max_volume = 0.05;
  GenerateOptions options;
  options.quiet = true;
  return generate_space(spec, options).mesh;
}

TEST(TracerMesh, UnpackedBasesGiveBackTheSpaceMeshTheChecksSee) {
  const SpaceMesh mesh = flat_box();
  const SpaceMesh back = unpack_space_mesh(pack_bases(mesh));
  EXPECT_EQ(back.tets, mesh.tets);
  EXPECT_EQ(back.neighbors, mesh.neighbors);
  EXPECT_EQ(back.boundary_faces.size(), mesh.boundary_faces.size());
  EXPECT_TRUE(check_mesh(back).passed()) << check_mesh(back).summary();
}

TEST(TracerMesh, LoadTellsItsStagesAndRefusesAMeshTheChecksReject) {
  const fs::path dir =
      fs::temp_directory_path() / ("spacemesh_tracer_mesh_" + std::to_string(getpid()));
  fs::create_directories(dir);
  SpaceMesh mesh = flat_box();
  write_vtu(mesh, (dir / "box.vtu").string());
  write_bases_file(mesh, (dir / "box.bases").string());
  for (const char* name : {"box.vtu", "box.bases"}) {
    std::map<std::string, double> last;
    TracerMeshOptions options;
    options.check = true;
    options.progress = [&](const std::string& stage, double fraction) { last[stage] = fraction; };
    load_tracer_mesh((dir / name).string(), options);
    EXPECT_EQ(last["reading"], 1.0) << name;
    EXPECT_TRUE(last.count("checking")) << name;
  }
  for (Tet& t : mesh.tets) std::swap(t[1], t[2]);
  compute_neighbors(mesh);
  rebuild_boundary_faces(mesh);
  write_bases_file(mesh, (dir / "negative.bases").string());
  TracerMeshOptions checked;
  checked.check = true;
  EXPECT_THROW(load_tracer_mesh((dir / "negative.bases").string(), checked), MeshCheckFailed);
  EXPECT_NO_THROW(load_tracer_mesh((dir / "negative.bases").string()));  // checks are opt-in
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spacemesh
