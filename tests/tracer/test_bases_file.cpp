// The .bases file: round trip, and rejection of corrupt files with errors that name the problem.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "spacemesh/io/bases_file.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

class BasesFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("spacemesh_bases_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    SpaceMesh space = grid_mesh({-1, -1, -1}, {1, 1, 1}, {3, 3, 3}, bumpy_embedding);
    // Two boundary ids, to see them survive the trip.
    space.boundary_names = {"outer", "top"};
    for (BoundaryFace& f : space.boundary_faces) {
      bool top = true;
      for (int32_t v : f.vertices) top = top && space.chart[v][2] == 1.0;
      if (top) f.boundary_id = 1;
    }
    space.metadata.space = "bumpy";
    packed_ = pack_bases(space);
    path_ = (dir_ / "mesh.bases").string();
    write_bases_file(packed_, path_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string read_bytes() const {
    std::ifstream in(path_, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  void write_bytes(const std::string& bytes) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  // Recomputes the trailing FNV-1a checksum, so that a deliberate edit reaches validation.
  static void reseal(std::string& bytes) {
    uint64_t hash = 0xcbf29ce484222325ull;
    for (size_t n = 0; n < bytes.size() - 8; ++n) {
      hash ^= static_cast<unsigned char>(bytes[n]);
      hash *= 0x100000001b3ull;
    }
    for (int n = 0; n < 8; ++n)
      bytes[bytes.size() - 8 + n] = static_cast<char>((hash >> (8 * n)) & 0xff);
  }
  static uint64_t u64_at(const std::string& bytes, size_t at) {
    uint64_t x = 0;
    for (int n = 0; n < 8; ++n)
      x |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[at + n])) << (8 * n);
    return x;
  }
  // Byte offset of section `id` from the section table.
  static size_t section_offset(const std::string& bytes, uint32_t id) {
    const uint32_t count = static_cast<unsigned char>(bytes[12]);
    for (uint32_t n = 0; n < count; ++n) {
      const size_t entry = 64 + 24 * n;
      if (static_cast<unsigned char>(bytes[entry]) == id) return u64_at(bytes, entry + 8);
    }
    return 0;
  }
  void expect_error_containing(const std::string& what) const {
    try {
      read_bases_file(path_);
      FAIL() << "a corrupt file was accepted; expected an error containing '" << what << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << "must name the file";
      EXPECT_EQ(e.exit_code(), 1);
    }
  }

  fs::path dir_;
  std::string path_;
  PackedMesh packed_;
};

TEST_F(BasesFile, RoundTripKeepsEverything) {
  const PackedMesh back = read_bases_file(path_);
  ASSERT_EQ(back.bases.size(), packed_.bases.size());
  for (size_t n = 0; n < back.bases.size(); ++n) {
    const PackedBase &a = back.bases[n], &b = packed_.bases[n];
    EXPECT_EQ(a.d, b.d);
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.h, b.h);
    EXPECT_EQ(a.i, b.i);
    EXPECT_EQ(a.j, b.j);
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.next, b.next);
    EXPECT_EQ(a.prev, b.prev);
    EXPECT_EQ(a.pair, b.pair);
    EXPECT_EQ(a.cpair, b.cpair);
  }
  EXPECT_EQ(back.tets, packed_.tets);
  EXPECT_EQ(back.face_boundary, packed_.face_boundary);
  EXPECT_EQ(back.chart, packed_.chart);
  EXPECT_EQ(back.embedding, packed_.embedding);
  EXPECT_EQ(back.boundary_names, packed_.boundary_names);
  EXPECT_EQ(back.space, "bumpy");
  int top_faces = 0;
  for (int32_t id : back.face_boundary) top_faces += id == 1;
  EXPECT_EQ(top_faces, 2 * 3 * 3);
  EXPECT_EQ(load_tracer_mesh(path_).bases.size(), packed_.bases.size());
}

TEST_F(BasesFile, EveryFlippedPayloadByteIsACheckumError) {
  const std::string good = read_bytes();
  // Spot-check bytes in the section table, every section and the trailer.
  for (size_t at = 64; at < good.size(); at += good.size() / 97 + 1) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    write_bytes(bad);
    expect_error_containing("checksum");
  }
}

TEST_F(BasesFile, TruncatedAndForeignFilesAreRejected) {
  const std::string good = read_bytes();
  write_bytes(good.substr(0, good.size() / 2));
  expect_error_containing("truncated");
  write_bytes(good.substr(0, 20));
  expect_error_containing("too short");
  std::string foreign = good;
  foreign[0] = 'X';
  write_bytes(foreign);
  expect_error_containing("magic");
  std::string future = good;
  future[8] = 9;
  write_bytes(future);
  expect_error_containing("version");
}

TEST_F(BasesFile, BadIndicesAreRejectedEvenWithAValidChecksum) {
  const std::string good = read_bytes();
  const size_t bases = section_offset(good, 1);
  ASSERT_GT(bases, 0u);
  // cpair of base 0 (bytes 60..63 of the record) pointing far outside the mesh.
  {
    std::string bad = good;
    for (int n = 0; n < 4; ++n) bad[bases + 60 + n] = static_cast<char>(n == 3 ? 0x40 : 0x00);
    reseal(bad);
    write_bytes(bad);
    expect_error_containing("cpair");
  }
  // next of base 5 pointing at another tet.
  {
    std::string bad = good;
    bad[bases + 5 * 64 + 48] = static_cast<char>(bad[bases + 5 * 64 + 48] + 24);
    reseal(bad);
    write_bytes(bad);
    expect_error_containing("next/prev/pair");
  }
  // A tet naming a vertex that does not exist.
  {
    std::string bad = good;
    const size_t tets = section_offset(good, 2);
    bad[tets + 3] = 0x7f;
    reseal(bad);
    write_bytes(bad);
    expect_error_containing("out of range");
  }
  // A negative height k.
  {
    std::string bad = good;
    bad[bases + 7 * 64 + 5 * 8 + 7] = static_cast<char>(bad[bases + 7 * 64 + 5 * 8 + 7] | 0x80);
    reseal(bad);
    write_bytes(bad);
    expect_error_containing("must be > 0");
  }
  // A frame value that no longer matches the embedding (a changed d).
  {
    std::string bad = good;
    bad[bases + 9 * 64 + 6] = static_cast<char>(bad[bases + 9 * 64 + 6] ^ 0x01);
    reseal(bad);
    write_bytes(bad);
    expect_error_containing("does not match");
  }
}

TEST(BasesPacking, DegenerateTetsAndBrokenNeighboursAreErrors) {
  SpaceMesh flat_in_r4 = grid_mesh({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, [](const Vec3& p) {
    return Vec4{p[0], p[1], 0.0, 0.0};
  });
  EXPECT_THROW(pack_bases(flat_in_r4), Error);
  SpaceMesh no_neighbors = grid_mesh({0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  no_neighbors.neighbors.clear();
  EXPECT_THROW(pack_bases(no_neighbors), Error);
}

TEST(BasesPacking, UnknownExtensionIsAnError) {
  EXPECT_THROW(load_tracer_mesh("mesh.obj"), Error);
}

}  // namespace
}  // namespace spacemesh::test
