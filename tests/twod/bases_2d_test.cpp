// The 2D .bases file: written atomically and read back equal; every truncation, every flipped
// byte, and a count or neighbour altered under a recomputed checksum is refused naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/content_hash.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          ("bases2d_" + std::string(info->name()) + "_" + name))
      .string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The bytes with their checksum recomputed, as a forger (or a buggy writer) would leave them.
std::string resealed(std::string bytes) {
  const uint64_t sum = fnv1a64(bytes.data(), bytes.size() - 8);
  for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>(sum >> (8 * i));
  return bytes;
}

std::string refusal(const std::string& path) {
  try {
    read_bases_2d(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

// The same reader on bytes in memory (the file-level loop would spend its time on the disk).
std::string refusal_of_bytes(const std::string& bytes) {
  try {
    parse_bases_2d(bytes, "mem.bases2d");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

SpaceMesh2D small_mesh(const std::string& space, double max_edge) {
  Space2DOptions options;
  options.space = space;
  options.max_edge = max_edge;
  if (space == "blackhole") options.parameters["r_out"] = 4;
  return generate_space_2d(options);
}

void expect_equal(const SpaceMesh2D& a, const SpaceMesh2D& b) {
  EXPECT_EQ(a.space, b.space);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.boundary_names, b.boundary_names);
  EXPECT_EQ(a.max_edge, b.max_edge);
  EXPECT_EQ(a.period, b.period);
  EXPECT_EQ(a.chart, b.chart);
  EXPECT_EQ(a.embedding, b.embedding);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.edge_boundary, b.edge_boundary);
  // The smooth surface bit for bit (NaN marks "none" and must come back NaN, so not ==).
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.jacobians.size(), b.jacobians.size());
  // memcmp must not be given the null data() of an empty vector (a mesh without normals).
  if (!a.normals.empty()) {
    EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3)), 0);
  }
  if (!a.jacobians.empty()) {
    EXPECT_EQ(std::memcmp(a.jacobians.data(), b.jacobians.data(),
                          a.jacobians.size() * sizeof(std::array<Vec3, 2>)),
              0);
  }
}

SpaceMesh2D mesh_of(const std::string& space, double max_edge,
                    const std::map<std::string, double>& parameters) {
  Space2DOptions options;
  options.space = space;
  options.max_edge = max_edge;
  options.parameters = parameters;
  return generate_space_2d(options);
}

// Where the smooth-surface records start: just before the checksum, 72 bytes per vertex.
size_t smooth_records(const std::string& bytes, const SpaceMesh2D& mesh) {
  return bytes.size() - 8 - 72 * mesh.embedding.size();
}

void put_f64(std::string& bytes, size_t at, double value) {
  uint64_t u = 0;
  std::memcpy(&u, &value, 8);
  for (int i = 0; i < 8; ++i) bytes[at + i] = static_cast<char>(u >> (8 * i));
}

TEST(Bases2D, RoundTripsEverySpaceKind) {
  // An annulus with two boundaries, the periodic torus, and an imported surface (no chart).
  TriangleSurface tetra;
  tetra.source = "tetrahedron";
  tetra.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetra.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const SpaceMesh2D& mesh :
       {small_mesh("blackhole", 0.8), small_mesh("torus", 0.8), surface_space_2d(tetra)}) {
    SCOPED_TRACE(mesh.space);
    const std::string path = temp_path(mesh.space + ".bases2d");
    write_bases_2d(mesh, path);
    EXPECT_TRUE(is_bases_2d(path));
    expect_equal(read_bases_2d(path), mesh);
    std::filesystem::remove(path);
  }
}

// Version 2 carries the generated spaces' exact normals and Jacobians, with the markers of "none"
// where the generator leaves NaN: the cone's apex (no normal, no Jacobian) and Flamm's horizon
// (r_in = rs: a normal but no Jacobian). Every generated kind reads back bit for bit.
TEST(Bases2D, TheSmoothSurfaceRoundTripsWithItsMarkers) {
  struct Kind {
    SpaceMesh2D mesh;
    bool apex, horizon;  // expects a vertex with no normal / with a normal and no Jacobian
  };
  const std::vector<Kind> kinds = {
      {mesh_of("flat", 0.5, {}), false, false},
      {mesh_of("blackhole", 0.6, {{"r_in", 1}, {"r_out", 4}}), false, true},
      {mesh_of("wormhole", 0.8, {{"r_out", 4}}), false, false},
      {mesh_of("hypercone", 0.3, {}), true, false},
      {mesh_of("torus", 0.8, {}), false, false}};
  for (const Kind& kind : kinds) {
    const SpaceMesh2D& mesh = kind.mesh;
    SCOPED_TRACE(mesh.space);
    ASSERT_EQ(mesh.normals.size(), mesh.embedding.size());
    const std::string path = temp_path(mesh.space + ".bases2d");
    write_bases_2d(mesh, path);
    const SpaceMesh2D back = read_bases_2d(path);
    expect_equal(back, mesh);
    int apexes = 0, horizons = 0;
    for (size_t v = 0; v < back.normals.size(); ++v) {
      const bool normal = std::isfinite(back.normals[v][0]);
      const bool jacobian = std::isfinite(back.jacobians[v][0][0]);
      apexes += !normal && !jacobian;
      horizons += normal && !jacobian;
    }
    EXPECT_EQ(apexes > 0, kind.apex);
    EXPECT_EQ(horizons > 0, kind.horizon);
    std::filesystem::remove(path);
  }
}

// The smooth-surface records are validated, not only checksummed: altered under a recomputed
// checksum, each is refused naming the file, the vertex and the field.
TEST(Bases2D, TamperedNormalsAndJacobiansAreRefused) {
  const SpaceMesh2D mesh = mesh_of("blackhole", 0.8, {{"r_out", 4}});
  const std::string path = temp_path("good.bases2d"), bad = temp_path("bad.bases2d");
  write_bases_2d(mesh, path);
  const std::string good = slurp(path);
  // A vertex off the horizon (it has a Jacobian) where the surface is tilted (so a normal turned
  // about the z axis is no longer orthogonal to it).
  size_t v = 0;
  while (v < mesh.normals.size() &&
         !(std::isfinite(mesh.jacobians[v][0][0]) && std::abs(mesh.normals[v][2]) < 0.95))
    ++v;
  ASSERT_LT(v, mesh.normals.size());
  const size_t at = smooth_records(good, mesh) + 72 * v;  // its normal, then d/dx, d/dy
  const Vec3 n = mesh.normals[v];
  const auto tampered = [&](const std::function<void(std::string&)>& alter) {
    std::string bytes = good;
    alter(bytes);
    spit(bad, resealed(bytes));
    return refusal(bad);
  };
  const std::string prefix = bad + ": corrupt 2D .bases file (vertex " + std::to_string(v) + "'s ";
  // A normal 1.01 long (still orthogonal and on the right side).
  std::string why = tampered([&](std::string& b) {
    for (int c = 0; c < 3; ++c) put_f64(b, at + 8 * c, 1.01 * n[c]);
  });
  EXPECT_EQ(why.rfind(prefix + "normal (", 0), 0u) << why;
  EXPECT_NE(why.find("has length 1.01"), std::string::npos) << why;
  EXPECT_NE(why.find(", not 1)"), std::string::npos) << why;
  // Within the bound: 1 + 1e-7 is accepted.
  why = tampered([&](std::string& b) {
    for (int c = 0; c < 3; ++c) put_f64(b, at + 8 * c, (1 + 1e-7) * n[c]);
  });
  EXPECT_EQ(why, "(accepted)");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  why = tampered([&](std::string& b) { put_f64(b, at, inf); });
  EXPECT_EQ(why.rfind(prefix + "normal (inf", 0), 0u) << why;
  EXPECT_NE(why.find("neither finite nor all NaN"), std::string::npos) << why;
  why = tampered([&](std::string& b) { put_f64(b, at + 8 * 4, nan); });  // one of d/dx's entries
  EXPECT_EQ(why.rfind(prefix + "Jacobian (", 0), 0u) << why;
  EXPECT_NE(why.find("neither finite nor all NaN"), std::string::npos) << why;
  why = tampered([&](std::string& b) {
    for (int c = 0; c < 3; ++c) put_f64(b, at + 8 * c, nan);
  });
  EXPECT_EQ(why, prefix + "Jacobian is finite but it has no normal)");
  // A unit normal turned away from the surface: a rotation about z keeps it unit, not orthogonal.
  why = tampered([&](std::string& b) {
    put_f64(b, at, n[1]);
    put_f64(b, at + 8, -n[0]);
  });
  EXPECT_NE(why.find("is not orthogonal to its Jacobian column d/d"), std::string::npos) << why;
  why = tampered([&](std::string& b) {
    for (int c = 0; c < 3; ++c) put_f64(b, at + 8 * c, -n[c]);
  });
  EXPECT_NE(why.find("on the wrong side"), std::string::npos) << why;
  // The flag cleared: the records no longer fill the file as counted.
  why = tampered([&](std::string& b) { b[12] = static_cast<char>(b[12] & ~2); });
  EXPECT_NE(why.find("do not fill"), std::string::npos) << why;
  // The writer checks the same, so that every file it writes is one the reader takes: a mesh
  // with a normal off the unit sphere is refused before anything is written.
  SpaceMesh2D off_unit = mesh;
  off_unit.normals[v] = scale(off_unit.normals[v], 1.01);
  std::filesystem::remove(bad);
  try {
    write_bases_2d(off_unit, bad);
    ADD_FAILURE() << "written";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ": cannot write the 2D .bases file (vertex " +
                                              std::to_string(v) + "'s normal (",
                                          0),
              0u)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(bad));
  std::filesystem::remove(path);
}

// A version-1 file (written by the reader's previous release: tests/twod/data) still loads, with
// no normals, so the walk estimates them; a version-1 file that claims the smooth records, and a
// version from the future, are refused by name.
TEST(Bases2D, AVersionOneFileLoadsWithoutNormals) {
  const std::string old_path = std::string(TWOD_DATA_DIR) + "/blackhole_v1.bases2d";
  const std::string old = slurp(old_path);
  ASSERT_EQ(old[8], 1);  // version 1 on disk
  const SpaceMesh2D mesh = read_bases_2d(old_path);
  EXPECT_EQ(mesh.space, "blackhole");
  EXPECT_GT(mesh.triangles.size(), 100u);
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_TRUE(mesh.jacobians.empty());
  EXPECT_EQ(refusal_of_bytes(old), "(accepted)");
  std::string bytes = old;
  bytes[12] = static_cast<char>(bytes[12] | 2);
  EXPECT_EQ(refusal_of_bytes(resealed(bytes)),
            "mem.bases2d: corrupt 2D .bases file (unknown flags 3 for version 1)");
  bytes = old;
  bytes[8] = 3;
  EXPECT_EQ(refusal_of_bytes(resealed(bytes)),
            "mem.bases2d: unsupported 2D .bases version 3 (this build reads versions 1 to 2)");
}

TEST(Bases2D, CorruptFilesAreRefusedNamingTheFile) {
  const SpaceMesh2D mesh = small_mesh("flat", 0.5);
  const std::string good_path = temp_path("good.bases2d"), bad = temp_path("bad.bases2d");
  write_bases_2d(mesh, good_path);
  const std::string good = slurp(good_path);
  ASSERT_GT(good.size(), 100u);
  EXPECT_EQ(refusal_of_bytes(good), "(accepted)");
  // Every truncation, and every byte with one bit flipped.
  for (size_t n = 0; n < good.size(); ++n) {
    const std::string why = refusal_of_bytes(good.substr(0, n));
    ASSERT_EQ(why.rfind("mem.bases2d: ", 0), 0u) << "cut to " << n << " bytes: " << why;
  }
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bytes = good;
    bytes[i] = static_cast<char>(bytes[i] ^ 0x10);
    const std::string why = refusal_of_bytes(bytes);
    ASSERT_EQ(why.rfind("mem.bases2d: ", 0), 0u) << "byte " << i << " flipped: " << why;
  }
  spit(bad, good.substr(0, good.size() / 2));  // and once through a file
  EXPECT_NE(refusal(bad).find(bad + ": corrupt 2D .bases file (checksum mismatch"),
            std::string::npos)
      << refusal(bad);
  // Altered under a recomputed checksum: the contents are validated, not only the sum.
  // The vertex count (offset 16) made huge: refused before anything is allocated.
  std::string bytes = good;
  bytes[16 + 6] = 0x7f;
  spit(bad, resealed(bytes));
  EXPECT_NE(refusal(bad).find("do not fill"), std::string::npos) << refusal(bad);
  // The first triangle's first neighbour (after the header, strings and vertex records).
  size_t header = 8 + 4 + 4 + 8 + 8 + 3 * 8 + 4 + mesh.space.size() + 4;
  for (const auto& [name, value] : mesh.parameters) header += 4 + name.size() + 8;
  header += 4;
  for (const std::string& name : mesh.boundary_names) header += 4 + name.size();
  const size_t neighbour = header + 40 * mesh.embedding.size() + 6 * 4;
  bytes = good;
  bytes[neighbour] = static_cast<char>(bytes[neighbour] + 1);
  spit(bad, resealed(bytes));
  EXPECT_NE(refusal(bad).find("neighbours are not those of its edges"), std::string::npos)
      << refusal(bad);
  // An edge length (the next field after the neighbours).
  bytes = good;
  bytes[neighbour + 12] = static_cast<char>(bytes[neighbour + 12] ^ 1);
  spit(bad, resealed(bytes));
  EXPECT_NE(refusal(bad).find("edge lengths are not those of its vertices"), std::string::npos)
      << refusal(bad);
  EXPECT_NE(refusal(temp_path("missing.bases2d")).find("cannot open"), std::string::npos);
  spit(bad, std::string("SMBASES") + '\0' + std::string(64, '\0'));
  EXPECT_NE(refusal(bad).find("is a 3D .bases file"), std::string::npos) << refusal(bad);
  std::filesystem::remove(good_path);
  std::filesystem::remove(bad);
}

// The 3D readers refuse a 2D .bases file by name, under any file name (read_bases_file itself,
// and load_tracer_mesh before it looks at the extension), and the 2D reader a 3D one; each file
// is recognised by its own magic number only.
TEST(Bases2D, EachDimensionsReaderRefusesTheOtherByName) {
  const std::string two = temp_path("disc.bases");  // the 3D extension on a 2D file
  const std::string two_named = temp_path("disc.bases2d");
  write_bases_2d(small_mesh("flat", 0.5), two);
  write_bases_2d(small_mesh("flat", 0.5), two_named);
  SpaceSpec spec;
  spec.space = "flat";
  spec.resolution.max_volume = 0.2;
  GenerateOptions options;
  options.quiet = true;
  const std::string three = temp_path("box.bases");
  write_bases_file(generate_space(spec, options).mesh, three);
  EXPECT_TRUE(is_bases_2d(two));
  EXPECT_FALSE(is_bases_3d(two));
  EXPECT_TRUE(is_bases_3d(three));
  EXPECT_FALSE(is_bases_2d(three));
  EXPECT_FALSE(is_bases_3d(temp_path("missing.bases")));
  const auto message = [](const std::function<void()>& read) {
    try {
      read();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  for (const std::string& path : {two, two_named}) {
    SCOPED_TRACE(path);
    const std::string expected = path + ": is a 2D .bases file";
    EXPECT_EQ(message([&] { load_tracer_mesh(path); }).rfind(expected, 0), 0u)
        << message([&] { load_tracer_mesh(path); });
  }
  const std::string direct = message([&] { read_bases_file(two); });
  EXPECT_EQ(direct.rfind(two + ": is a 2D .bases file", 0), 0u) << direct;
  EXPECT_NE(direct.find("this command takes a 3D space-mesh"), std::string::npos) << direct;
  const std::string reverse = message([&] { read_bases_2d(three); });
  EXPECT_EQ(reverse, three + ": is a 3D .bases file; this command takes a 2D space-mesh");
  EXPECT_NO_THROW(load_tracer_mesh(three));
  for (const std::string& path : {two, two_named, three}) std::filesystem::remove(path);
}

}  // namespace
}  // namespace spacemesh
