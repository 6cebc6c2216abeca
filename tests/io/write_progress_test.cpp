// Writing tells how far it is: the .vtu writer its stages and VTK's fraction, the .bases writer
// each stage in order with fractions that grow to 1, and write_file_atomically the fraction of
// the bytes written (for the progress lines of `spacemesh generate`, issue 12 item 16).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "../meshing/test_meshes.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/packed_bases.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(getpid()));
}

using Calls = std::vector<std::pair<std::string, double>>;

// Within each stage the fractions never fall; the stages come in the order given, each once.
void expect_stages(const Calls& calls, const std::vector<std::string>& order) {
  std::vector<std::string> seen;
  double last = -2;
  for (const auto& [stage, fraction] : calls) {
    if (seen.empty() || seen.back() != stage) {
      seen.push_back(stage);
      last = -2;
    }
    EXPECT_GE(fraction, last) << stage;
    EXPECT_LE(fraction, 1.0) << stage;
    last = fraction;
  }
  EXPECT_EQ(seen, order);
}

TEST(WriteProgress, VtuWriterTellsItsStagesAndEndsAtOne) {
  const SpaceMesh mesh = testing::cube_grid(6);
  Calls calls;
  VtuWriteOptions options;
  options.progress = [&](const std::string& stage, double f) { calls.emplace_back(stage, f); };
  const fs::path path = temp("write_progress.vtu");
  write_vtu(mesh, path.string(), options);
  expect_stages(calls, {"building arrays", "writing"});
  ASSERT_FALSE(calls.empty());
  EXPECT_DOUBLE_EQ(calls.back().second, 1.0);
  fs::remove(path);
}

TEST(WriteProgress, BasesWriterTellsEveryStageInOrder) {
  const PackedMesh packed = pack_bases(testing::cube_grid(6));
  Calls calls;
  const fs::path path = temp("write_progress.bases");
  write_bases_file(packed, path.string(),
                   [&](const std::string& stage, double f) { calls.emplace_back(stage, f); });
  expect_stages(calls, {"validating", "encoding", "assembling", "checksumming", "writing"});
  double encoded = 0, written = 0;
  for (const auto& [stage, f] : calls) {
    if (stage == "encoding") encoded = f;
    if (stage == "writing") written = f;
  }
  EXPECT_GT(encoded, 0.99);
  EXPECT_DOUBLE_EQ(written, 1.0);
  // What was written with progress reads back as the mesh.
  EXPECT_EQ(read_bases_file(path.string()).tets, packed.tets);
  fs::remove(path);
}

TEST(WriteProgress, AtomicWriteTellsTheFractionOfTheBytes) {
  const std::string bytes((size_t{64} << 20) + 12345, 'x');  // two pieces
  std::vector<double> fractions;
  const fs::path path = temp("write_progress.bin");
  write_file_atomically(path.string(), bytes, [&](double f) { fractions.push_back(f); });
  ASSERT_EQ(fractions.size(), 2u);
  EXPECT_NEAR(fractions[0], static_cast<double>(size_t{64} << 20) / bytes.size(), 1e-12);
  EXPECT_DOUBLE_EQ(fractions[1], 1.0);
  EXPECT_EQ(fs::file_size(path), bytes.size());
  fs::remove(path);
}

}  // namespace
}  // namespace spacemesh::test
