// .vtu round trip through VTK's writer and reader, and the reader's refusal of bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "spacemesh/io/vtu_io.h"
#include "spacemesh/util/error.h"
#include "spacemesh/meshing/spaces.h"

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
    write_vtu(m, path, {compress, true});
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
