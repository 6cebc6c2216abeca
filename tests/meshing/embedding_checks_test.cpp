// check_mesh catches a corrupted embedding (issue 12, item 5): the file's w array must equal the
// embedding's w, and with the spec stored, every vertex must sit on the space's embedding.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh {
namespace {

const CheckResult& result(const CheckReport& report, const std::string& name) {
  for (const CheckResult& r : report.results)
    if (r.name == name) return r;
  throw std::runtime_error("no check " + name);
}

// A small hypercone mesh, written and read back, as `spacemesh check` sees it.
SpaceMesh hypercone_from_file() {
  SpaceSpec spec;
  spec.space = "hypercone";
  spec.resolution.max_volume = 0.05;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const GenerateResult generated = generate_space(spec, options);
  const std::string path =
      ::testing::TempDir() + "/embedding_checks_" + std::to_string(getpid()) + ".vtu";
  write_vtu(generated.mesh, path, {});
  SpaceMesh mesh = read_vtu(path);
  std::remove(path.c_str());
  return mesh;
}

TEST(EmbeddingChecks, AnIntactMeshPasses) {
  const SpaceMesh mesh = hypercone_from_file();
  ASSERT_FALSE(mesh.stored_w.empty());
  const CheckReport report = check_mesh(mesh);
  EXPECT_TRUE(report.passed()) << report.summary();
  EXPECT_TRUE(result(report, "w_array").applicable);
  EXPECT_TRUE(result(report, "embedding_matches_space").applicable);
}

TEST(EmbeddingChecks, AFlippedWArrayValueFails) {
  SpaceMesh mesh = hypercone_from_file();
  mesh.stored_w[7] = 7e-155;
  const CheckReport report = check_mesh(mesh);
  const CheckResult& w = result(report, "w_array");
  EXPECT_EQ(w.violations, 1u) << report.summary();
  EXPECT_EQ(w.first_offenders, std::vector<int64_t>{7});
  EXPECT_FALSE(report.passed());
}

TEST(EmbeddingChecks, AnEmbeddingOffTheSpaceFails) {
  // The corruption: one vertex's w flipped to 7e-155 (in both copies), and one x moved.
  SpaceMesh mesh = hypercone_from_file();
  mesh.embedding[3][3] = 7e-155;
  mesh.stored_w[3] = 7e-155;
  mesh.embedding[11][0] += 1e-6;
  const CheckReport report = check_mesh(mesh);
  EXPECT_TRUE(result(report, "w_array").passed());
  const CheckResult& e = result(report, "embedding_matches_space");
  EXPECT_EQ(e.violations, 2u) << report.summary();
  EXPECT_EQ(e.first_offenders, (std::vector<int64_t>{3, 11}));
  EXPECT_FALSE(report.passed());
}

TEST(EmbeddingChecks, WithoutASpecTheSpaceCheckDoesNotApply) {
  SpaceMesh mesh = hypercone_from_file();
  mesh.metadata.spec_toml.clear();
  mesh.stored_w.clear();
  const CheckReport report = check_mesh(mesh);
  EXPECT_FALSE(result(report, "embedding_matches_space").applicable);
  EXPECT_FALSE(result(report, "w_array").applicable);
  EXPECT_TRUE(report.passed()) << report.summary();
}

TEST(EmbeddingChecks, ExtrusionRecipesAreNotApplicable) {
  SpaceSpec spec;
  spec.space = "hypercone-extruded";
  GenerateOptions options;
  options.quiet = true;
  const GenerateResult generated = generate_space(spec, options);
  EXPECT_FALSE(result(generated.checks, "embedding_matches_space").applicable);
  EXPECT_TRUE(generated.checks.passed()) << generated.checks.summary();
}

}  // namespace
}  // namespace spacemesh
