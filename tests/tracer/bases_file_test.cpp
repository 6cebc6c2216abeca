// The .bases file: round trip, and rejection of corrupt files with errors that name the problem.
#include "spacemesh/io/bases_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/smooth_data.h"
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
    // The smooth data of the same graph (Jacobian by central differences), with one vertex
    // marked as having no smooth normal.
    Embedding bumpy;
    bumpy.map = bumpy_embedding;
    for (const Vec3& p : space.chart) {
      const std::array<Vec4, 3> j = embedding_jacobian(bumpy, p);
      space.vertex_jacobians.push_back(j);
      space.vertex_normals.push_back(hyperplane_normal(j[0], j[1], j[2]));
    }
    space.vertex_normals[kVertexWithoutNormal].fill(NAN);
    for (Vec4& column : space.vertex_jacobians[kVertexWithoutNormal]) column.fill(NAN);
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

  static constexpr size_t kVertexWithoutNormal = 6;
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
  ASSERT_EQ(back.vertex_normals.size(), packed_.chart.size());
  ASSERT_EQ(back.vertex_jacobians.size(), packed_.chart.size());
  for (size_t v = 0; v < packed_.chart.size(); ++v) {
    if (v == kVertexWithoutNormal) {
      EXPECT_TRUE(std::isnan(back.vertex_normals[v][0]) &&
                  std::isnan(back.vertex_jacobians[v][2][3]));
      continue;
    }
    EXPECT_EQ(back.vertex_normals[v], packed_.vertex_normals[v]) << v;
    EXPECT_EQ(back.vertex_jacobians[v], packed_.vertex_jacobians[v]) << v;
  }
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

// Version 2's smooth data: sections 8 (normals) and 9 (Jacobians), flagged in the header word at
// byte 48.
TEST_F(BasesFile, NonUnitNormalIsRejectedByVertex) {
  std::string bad = read_bytes();
  const size_t normals = section_offset(bad, 8);
  ASSERT_GT(normals, 0u);
  const double doubled_w = 2.0 * packed_.vertex_normals[3][3];
  std::memcpy(&bad[normals + 3 * 32 + 3 * 8], &doubled_w, 8);  // little-endian host, as the writer
  reseal(bad);
  write_bytes(bad);
  expect_error_containing("vertex 3: the normal is not unit");
}

TEST_F(BasesFile, NormalNotOrthogonalToTheJacobianIsRejected) {
  std::string bad = read_bytes();
  const size_t jacobians = section_offset(bad, 9);
  ASSERT_GT(jacobians, 0u);
  const double tilted = packed_.vertex_jacobians[2][1][3] + 0.25;  // J_y's w component
  std::memcpy(&bad[jacobians + 2 * 96 + 1 * 32 + 3 * 8], &tilted, 8);
  reseal(bad);
  write_bytes(bad);
  expect_error_containing("vertex 2: the normal is not orthogonal to the Jacobian column J_y");
}

TEST_F(BasesFile, PartlyNaNNormalIsRejected) {
  std::string bad = read_bytes();
  const size_t normals = section_offset(bad, 8);
  const double nan = NAN;
  std::memcpy(&bad[normals + 4 * 32 + 8], &nan, 8);
  reseal(bad);
  write_bytes(bad);
  expect_error_containing("vertex 4: the normal mixes NaN");
}

TEST_F(BasesFile, SmoothDataFlagsMustMatchTheSections) {
  const std::string good = read_bytes();
  ASSERT_EQ(u64_at(good, 48), 3u);  // normals and Jacobians
  std::string bad = good;
  bad[48] = 1;  // Jacobians present but not flagged
  reseal(bad);
  write_bytes(bad);
  expect_error_containing("section vertex_jacobians is present but not flagged");
  bad = good;
  bad[48] = 7;
  reseal(bad);
  write_bytes(bad);
  expect_error_containing("unknown flags 7");
}

TEST_F(BasesFile, FileWithoutSmoothDataLoadsWithEmptyArrays) {
  PackedMesh plain = packed_;
  plain.vertex_normals.clear();
  plain.vertex_jacobians.clear();
  write_bases_file(plain, path_);
  std::string bytes = read_bytes();
  EXPECT_EQ(u64_at(bytes, 48), 0u);
  EXPECT_EQ(section_offset(bytes, 8), 0u);
  EXPECT_TRUE(read_bases_file(path_).vertex_normals.empty());
  // The same bytes as version 1 wrote them: version 1, and the flags word reserved as zero.
  bytes[8] = 1;
  reseal(bytes);
  write_bytes(bytes);
  const PackedMesh back = read_bases_file(path_);
  EXPECT_TRUE(back.vertex_normals.empty());
  EXPECT_TRUE(back.vertex_jacobians.empty());
  EXPECT_EQ(back.embedding, packed_.embedding);
}

TEST(BasesVersion1, CommittedVersion1FileLoads) {
  std::ifstream in(SPACEMESH_VERSION1_BASES, std::ios::binary);
  std::string head(12, '\0');
  in.read(head.data(), 12);
  ASSERT_EQ(head[8], 1) << "the committed file must stay a version-1 file";
  const PackedMesh m = read_bases_file(SPACEMESH_VERSION1_BASES);
  EXPECT_GT(m.tet_count(), 0u);
  EXPECT_TRUE(m.vertex_normals.empty());
  EXPECT_TRUE(m.vertex_jacobians.empty());
}

TEST(BasesPacking, SmoothDataOfTheWrongSizeIsRefused) {
  SpaceMesh m = grid_mesh({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, bumpy_embedding);
  m.vertex_normals.assign(m.chart.size() - 1, Vec4{0, 0, 0, 1});
  EXPECT_THROW(pack_bases(m), Error);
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
