// .vtu round trip through VTK's writer and reader, and the reader's refusal of bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../meshing/test_meshes.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

namespace fs = std::filesystem;

std::string temp(const std::string& name) {
  return (fs::temp_directory_path() / ("spacemesh_vtu_" + name)).string();
}

SpaceMesh sample(const std::string& space, double max_edge) {
  SpaceSpec s;
  s.space = space;
  s.resolution.max_edge = max_edge;
  GenerateOptions o;
  o.quiet = true;
  return generate_space(s, o).mesh;
}

void expect_same_mesh(const SpaceMesh& a, const SpaceMesh& b) {
  ASSERT_EQ(a.chart.size(), b.chart.size());
  ASSERT_EQ(a.tets.size(), b.tets.size());
  EXPECT_EQ(a.chart, b.chart);  // bit-identical: binary appended data
  EXPECT_EQ(a.embedding, b.embedding);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.boundary_names, b.boundary_names);
  ASSERT_EQ(a.boundary_faces.size(), b.boundary_faces.size());
  for (size_t i = 0; i < a.boundary_faces.size(); ++i) {
    EXPECT_EQ(a.boundary_faces[i].vertices, b.boundary_faces[i].vertices);
    EXPECT_EQ(a.boundary_faces[i].boundary_id, b.boundary_faces[i].boundary_id);
  }
  EXPECT_EQ(a.metadata.space, b.metadata.space);
  EXPECT_EQ(a.metadata.parameters, b.metadata.parameters);
  EXPECT_EQ(a.metadata.options, b.metadata.options);
  EXPECT_EQ(a.metadata.spec_toml, b.metadata.spec_toml);
  EXPECT_EQ(a.prisms.prism_vertices, b.prisms.prism_vertices);
  EXPECT_EQ(a.prisms.tet_prism, b.prisms.tet_prism);
}

TEST(Vtu, RoundTripKeepsCountsArraysAndMetadata) {
  const SpaceMesh m = sample("wormhole", 3.0);
  for (bool compress : {false, true}) {
    const std::string path = temp(compress ? "rt_z.vtu" : "rt.vtu");
    write_vtu(m, path, {compress, true, {}});
    expect_same_mesh(m, read_vtu(path));
    fs::remove(path);
  }
}

TEST(Vtu, RoundTripKeepsPrismRecord) {
  SpaceSpec s;
  s.space = "cubic-wormhole";
  GenerateOptions o;
  o.quiet = true;
  const SpaceMesh m = generate_space(s, o).mesh;
  ASSERT_FALSE(m.prisms.prism_vertices.empty());
  const std::string path = temp("prisms.vtu");
  write_vtu(m, path);
  expect_same_mesh(m, read_vtu(path));
  fs::remove(path);
}

TEST(Vtu, SpecInFieldDataRegeneratesTheSameMesh) {
  const SpaceMesh m = sample("blackhole", 4.0);
  const std::string path = temp("regen.vtu");
  write_vtu(m, path);
  const SpaceMesh back = read_vtu(path);
  GenerateOptions o;
  o.quiet = true;
  const SpaceMesh again =
      generate_space(parse_spec_text(back.metadata.spec_toml, "field data"), o).mesh;
  EXPECT_EQ(again.tets, m.tets);
  EXPECT_EQ(again.chart, m.chart);
  fs::remove(path);
}

// Minimal ASCII .vtu files, written by hand, to exercise the reader's validation.
std::string ascii_vtu(const std::string& cell_type, const std::string& point_data,
                      const std::string& coords = "0 0 0  1 0 0  0 1 0  0 0 1") {
  return "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n"
         "<PointData>" +
         point_data +
         "</PointData>\n"
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" +
         coords +
         "</DataArray></Points>\n"
         "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 "
         "3</DataArray>"
         "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" +
         cell_type +
         "</DataArray>"
         "</Cells></Piece></UnstructuredGrid></VTKFile>\n";
}

const std::string kEmbedding =
    "<DataArray type=\"Float64\" Name=\"embedding\" NumberOfComponents=\"4\" format=\"ascii\">"
    "0 0 0 0  1 0 0 0  0 1 0 0  0 0 1 0</DataArray>";

std::string read_error(const std::string& name, const std::string& contents) {
  const std::string path = temp(name);
  std::ofstream(path) << contents;
  std::string message;
  try {
    read_vtu(path);
  } catch (const Error& e) {
    message = e.what();
  }
  fs::remove(path);
  EXPECT_NE(message.find(path), std::string::npos) << "message must name the file: " << message;
  return message;
}

TEST(Vtu, HandWrittenTetIsAccepted) {
  const std::string path = temp("one.vtu");
  std::ofstream(path) << ascii_vtu("10", kEmbedding);
  const SpaceMesh m = read_vtu(path);
  EXPECT_EQ(m.tets.size(), 1u);
  EXPECT_EQ(m.boundary_faces.size(), 4u);
  fs::remove(path);
}

TEST(Vtu, NotXmlIsRejected) {
  EXPECT_NE(read_error("junk.vtu", "solid ascii\nfacet\n").find("not a VTK XML file"),
            std::string::npos);
}

TEST(Vtu, MissingEmbeddingIsRejected) {
  EXPECT_NE(read_error("noemb.vtu", ascii_vtu("10", "")).find("\"embedding\" is missing"),
            std::string::npos);
}

TEST(Vtu, WrongCellTypeIsRejected) {
  const std::string m = read_error("hex.vtu", ascii_vtu("9", kEmbedding));  // VTK_QUAD
  EXPECT_NE(m.find("VTK_TETRA"), std::string::npos) << m;
}

TEST(Vtu, NaNPointIsRejected) {
  const std::string m =
      read_error("nan.vtu", ascii_vtu("10", kEmbedding, "0 0 0  1 0 0  0 nan 0  0 0 1"));
  EXPECT_NE(m.find("point 2"), std::string::npos) << m;
}

TEST(Vtu, RoundTripKeepsVertexNormalsAndJacobians) {
  SpaceMesh m = testing::curved_graph_grid(3);
  m.vertex_normals[4].fill(NAN);  // a vertex without a smooth normal stays all-NaN
  for (Vec4& column : m.vertex_jacobians[4]) column.fill(NAN);
  for (bool compress : {false, true}) {
    const std::string path = temp(compress ? "smooth_z.vtu" : "smooth.vtu");
    write_vtu(m, path, {compress, false, {}});
    const SpaceMesh back = read_vtu(path);
    expect_same_mesh(m, back);
    ASSERT_EQ(back.vertex_normals.size(), m.vertex_normals.size());
    ASSERT_EQ(back.vertex_jacobians.size(), m.vertex_jacobians.size());
    for (size_t v = 0; v < m.chart.size(); ++v) {
      for (int c = 0; c < 4; ++c) {
        if (v == 4) {
          EXPECT_TRUE(std::isnan(back.vertex_normals[v][c]));
          continue;
        }
        EXPECT_EQ(back.vertex_normals[v][c], m.vertex_normals[v][c]) << v;
        for (int axis = 0; axis < 3; ++axis)  // J_x, J_y, J_z keep their order
          EXPECT_EQ(back.vertex_jacobians[v][axis][c], m.vertex_jacobians[v][axis][c]) << v;
      }
    }
    fs::remove(path);
  }
}

TEST(Vtu, MeshWithoutSmoothDataReadsBackEmpty) {
  const std::string path = temp("plain.vtu");
  write_vtu(testing::cube_grid(2), path);
  const SpaceMesh back = read_vtu(path);
  EXPECT_TRUE(back.vertex_normals.empty());
  EXPECT_TRUE(back.vertex_jacobians.empty());
  fs::remove(path);
}

const std::string kUnitNormals = "0 0 0 1  0 0 0 1  0 0 0 1  0 0 0 1";

std::string point_array(const std::string& name, int components, const std::string& values) {
  return "<DataArray type=\"Float64\" Name=\"" + name + "\" NumberOfComponents=\"" +
         std::to_string(components) + "\" format=\"ascii\">" + values + "</DataArray>";
}

TEST(Vtu, HandWrittenNormalsAreRead) {
  const std::string path = temp("normals.vtu");
  std::ofstream(path) << ascii_vtu("10", kEmbedding + point_array("normal", 4, kUnitNormals));
  const SpaceMesh m = read_vtu(path);
  ASSERT_EQ(m.vertex_normals.size(), 4u);
  EXPECT_EQ(m.vertex_normals[2], (Vec4{0, 0, 0, 1}));
  EXPECT_TRUE(m.vertex_jacobians.empty());
  fs::remove(path);
}

TEST(Vtu, NormalWithThreeComponentsIsRejected) {
  const std::string m = read_error(
      "normal3.vtu",
      ascii_vtu("10", kEmbedding + point_array("normal", 3, "0 0 1  0 0 1  0 0 1  0 0 1")));
  EXPECT_NE(m.find("\"normal\" must have 4 components"), std::string::npos) << m;
}

TEST(Vtu, JacobianWithFourComponentsIsRejected) {
  const std::string m = read_error(
      "jacobian4.vtu", ascii_vtu("10", kEmbedding + point_array("jacobian", 4, kUnitNormals)));
  EXPECT_NE(m.find("\"jacobian\" must have 12 components"), std::string::npos) << m;
}

TEST(Vtu, NormalMixingNaNAndNumbersIsRejected) {
  const std::string m = read_error(
      "normal_nan.vtu",
      ascii_vtu("10",
                kEmbedding + point_array("normal", 4, "0 0 0 1  0 0 0 1  0 nan 0 1  0 0 0 1")));
  EXPECT_NE(m.find("\"normal\" of point 2"), std::string::npos) << m;
}

TEST(Vtu, MissingFileIsNamed) {
  try {
    read_vtu("/nonexistent/mesh.vtu");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.vtu"), std::string::npos);
  }
}

}  // namespace
}  // namespace spacemesh
