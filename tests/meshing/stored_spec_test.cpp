// The spec a generated mesh stores regenerates that mesh: for every shipped space, generating
// again from the stored spec (what `spacemesh generate --from` does) gives the same vertices and
// tets, from another working directory too, and the stored spec names every resolved value.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "spacemesh/io/surface_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

class StoredSpec : public ::testing::TestWithParam<std::string> {};

GenerateOptions quiet_options() {
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  return options;
}

TEST_P(StoredSpec, RegeneratesTheSameMeshFromAnotherDirectory) {
  const std::string file = std::string(SPACEMESH_DATA_DIR) + "/spaces/" + GetParam() + ".toml";
  const SpaceSpec spec = parse_spec_file(file);
  const SpaceMesh first = generate_space(spec, quiet_options(), read_surface).mesh;
  const std::string stored = first.metadata.spec_toml;
  ASSERT_FALSE(stored.empty());
  const SpaceSpec again = parse_spec_text(stored, "the stored spec");
  // Relative surface paths would break here: the regeneration runs from the temp directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  SpaceMesh second;
  try {
    second = generate_space(again, quiet_options(), read_surface).mesh;
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
  fs::current_path(cwd);
  ASSERT_EQ(second.vertex_count(), first.vertex_count()) << stored;
  ASSERT_EQ(second.tet_count(), first.tet_count()) << stored;
  EXPECT_EQ(second.embedding, first.embedding);
  EXPECT_EQ(second.edge_lengths, first.edge_lengths);
  EXPECT_EQ(second.tets, first.tets);
  EXPECT_EQ(second.metadata.spec_toml, stored) << "the stored spec is a fixed point";
  // The resolved values are stored, not left to defaults that could change: the domain where the
  // space takes one, and the resolution bound TetGen ran with.
  const SpaceInfo& info = space_info(spec.space);
  if (!info.default_domain.empty()) {
    EXPECT_FALSE(again.domain.empty()) << stored;
  }
  const bool recipe =
      std::find(info.settings.begin(), info.settings.end(), "steps") != info.settings.end();
  if (!recipe) {
    const Resolution& r = again.resolution;
    EXPECT_TRUE(r.max_volume > 0 || r.max_edge > 0 || r.tolerance > 0) << stored;
  }
  for (const std::string& surface : again.inner_surfaces)
    EXPECT_TRUE(fs::path(surface).is_absolute()) << surface;
  if (!again.outer_surface.empty()) {
    EXPECT_TRUE(fs::path(again.outer_surface).is_absolute());
  }
}

// Surface files given relative to the working directory (as on the command line) are stored by
// absolute path, so the stored spec regenerates the mesh from anywhere.
TEST(StoredSpecSurfaces, RelativeSurfacePathsAreStoredAbsolute) {
  SpaceSpec spec = parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/surfaces.toml");
  const fs::path cwd = fs::current_path();
  fs::current_path(std::string(SPACEMESH_DATA_DIR) + "/surfaces");
  spec.outer_surface = "cube_outer.off";
  spec.inner_surfaces = {"sphere_hole.off"};
  std::string stored;
  try {
    stored = generate_space(spec, quiet_options(), read_surface).mesh.metadata.spec_toml;
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
  fs::current_path(fs::temp_directory_path());
  const SpaceSpec again = parse_spec_text(stored, "the stored spec");
  bool regenerated = false;
  try {
    regenerated = generate_space(again, quiet_options(), read_surface).mesh.tet_count() > 0;
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what() << "\n" << stored;
  }
  fs::current_path(cwd);
  EXPECT_TRUE(regenerated);
  EXPECT_TRUE(fs::path(again.outer_surface).is_absolute()) << stored;
}

// The stored spec records what the surface files held: regenerating after a surface file changed
// is refused with a message naming the file (the same spec would give another mesh), and a spec
// without hashes (hand-written) meshes whatever the files hold.
TEST(StoredSpecSurfaces, ChangedSurfaceFileIsRefusedByItsContentHash) {
  const fs::path dir = fs::temp_directory_path() / ("stored_spec_hash_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path surfaces = fs::path(SPACEMESH_DATA_DIR) / "surfaces";
  fs::copy_file(surfaces / "cube_outer.off", dir / "outer.off",
                fs::copy_options::overwrite_existing);
  fs::copy_file(surfaces / "sphere_hole.off", dir / "hole.off",
                fs::copy_options::overwrite_existing);
  SpaceSpec spec = parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/surfaces.toml");
  spec.outer_surface = (dir / "outer.off").string();
  spec.inner_surfaces = {(dir / "hole.off").string()};
  const std::string stored =
      generate_space(spec, quiet_options(), read_surface).mesh.metadata.spec_toml;
  const SpaceSpec again = parse_spec_text(stored, "the stored spec");
  EXPECT_EQ(again.outer_surface_hash.rfind("fnv1a64:", 0), 0u) << stored;
  ASSERT_EQ(again.inner_surface_hashes.size(), 1u) << stored;
  // Unchanged files: regenerates.
  EXPECT_GT(generate_space(again, quiet_options(), read_surface).mesh.tet_count(), 0u);
  // The hole's file gains a comment line: the same geometry, another file, so still refused
  // (the hash is of the bytes).
  {
    std::ofstream append(dir / "hole.off", std::ios::app);
    append << "# edited\n";
  }
  try {
    (void)generate_space(again, quiet_options(), read_surface);
    ADD_FAILURE() << "a changed surface was meshed under the old spec";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find((dir / "hole.off").string() + ": the surface changed"),
              std::string::npos)
        << message;
  }
  // Without the hashes the spec meshes the file as it is now.
  SpaceSpec unhashed = again;
  unhashed.outer_surface_hash.clear();
  unhashed.inner_surface_hashes.clear();
  EXPECT_GT(generate_space(unhashed, quiet_options(), read_surface).mesh.tet_count(), 0u);
  // One hash per inner surface, or the spec is refused.
  const std::string wrong_count = "space = \"surfaces\"\n[surfaces]\nouter = \"" +
                                  (dir / "outer.off").string() +
                                  "\"\ninner_hashes = [\"fnv1a64:0\"]\n";
  EXPECT_THROW((void)parse_spec_text(wrong_count, "x.toml"), Error);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(ShippedSpaces, StoredSpec,
                         ::testing::Values("flat", "blackhole", "wormhole", "blackhole-isotropic",
                                           "hypercone", "expr", "surfaces", "blackhole-extruded",
                                           "wormhole-extruded", "hypercone-extruded",
                                           "cubic-wormhole", "hyperbolic", "spherical", "metric",
                                           "ellis", "kerr-slice"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace spacemesh::test
