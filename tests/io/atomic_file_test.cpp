// Outputs appear whole or not at all.
#include "spacemesh/io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "spacemesh/io/vtu_io.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("spacemesh_atomic_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(AtomicOutput, UncommittedOutputLeavesNothingAndKeepsTheOldFile) {
  const fs::path dir = fresh_dir("keep");
  const fs::path target = dir / "out.txt";
  write_file_atomically(target.string(), "old");
  {
    AtomicOutput out(target.string());
    std::ofstream(out.temp_path()) << "half a fil";
    // No commit: as if the writer failed midway.
  }
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicOutput, CommitReplacesTheTarget) {
  const fs::path dir = fresh_dir("commit");
  const fs::path target = dir / "out.txt";
  write_file_atomically(target.string(), "old");
  write_file_atomically(target.string(), "new");
  EXPECT_EQ(slurp(target), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicOutput, MissingDirectoryIsNamed) {
  try {
    write_file_atomically("/nonexistent-spacemesh-dir/out.vtu", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-spacemesh-dir"), std::string::npos);
  }
}

TEST(AtomicOutput, FailedVtuWriteLeavesNoFile) {
  const fs::path dir = fresh_dir("vtu");
  SpaceMesh empty;
  // Writing into a directory path fails; nothing may be left behind.
  EXPECT_THROW(write_vtu(empty, dir.string()), Error);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
}

}  // namespace
}  // namespace spacemesh
