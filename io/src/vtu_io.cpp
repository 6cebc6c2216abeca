// .vtu and boundary .vtp through VTK's XML writers and readers.
#include "spacemesh/io/vtu_io.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/quality.h"
#include "spacemesh/util/error.h"
#include "vtk_errors.h"
#include "vtk_xml_helpers.h"
#include "vtu_checks.h"

namespace spacemesh {

namespace {

vtkSmartPointer<vtkPoints> chart_points(const SpaceMesh& mesh) {
  auto points = make<vtkPoints>();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.chart.size()));
  for (size_t i = 0; i < mesh.chart.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), mesh.chart[i].data());
  return points;
}

vtkSmartPointer<vtkDoubleArray> embedding_array(const SpaceMesh& mesh) {
  auto e = make<vtkDoubleArray>();
  e->SetName("embedding");
  e->SetNumberOfComponents(4);
  e->SetNumberOfTuples(static_cast<vtkIdType>(mesh.embedding.size()));
  for (size_t i = 0; i < mesh.embedding.size(); ++i)
    e->SetTypedTuple(static_cast<vtkIdType>(i), mesh.embedding[i].data());
  return e;
}

// Per-vertex smooth data: `normal` (4 components) and `jacobian` (12, J_x then J_y then J_z).
vtkSmartPointer<vtkDoubleArray> normal_array(const SpaceMesh& mesh) {
  auto a = make<vtkDoubleArray>();
  a->SetName("normal");
  a->SetNumberOfComponents(4);
  a->SetNumberOfTuples(static_cast<vtkIdType>(mesh.vertex_normals.size()));
  for (size_t i = 0; i < mesh.vertex_normals.size(); ++i)
    a->SetTypedTuple(static_cast<vtkIdType>(i), mesh.vertex_normals[i].data());
  return a;
}

vtkSmartPointer<vtkDoubleArray> jacobian_array(const SpaceMesh& mesh) {
  auto a = make<vtkDoubleArray>();
  a->SetName("jacobian");
  a->SetNumberOfComponents(12);
  a->SetNumberOfTuples(static_cast<vtkIdType>(mesh.vertex_jacobians.size()));
  for (size_t i = 0; i < mesh.vertex_jacobians.size(); ++i)
    for (int column = 0; column < 3; ++column)
      for (int c = 0; c < 4; ++c)
        a->SetTypedComponent(static_cast<vtkIdType>(i), 4 * column + c,
                             mesh.vertex_jacobians[i][column][c]);
  return a;
}

// Reads point data `name` with `components` per point into `out` (absent: left empty). Each
// point's tuple is all finite or all NaN (a vertex without a smooth normal); whether the values
// are unit and orthogonal is for `spacemesh check` (vertex_normals) to report.
void read_smooth_array(vtkUnstructuredGrid* grid, const std::string& path, const char* name,
                       int components, std::vector<double>& out) {
  vtkDataArray* a = grid->GetPointData()->GetArray(name);
  if (!a) return;
  const vtkIdType np = grid->GetNumberOfPoints();
  if (a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != np)
    throw Error(path + ": point data \"" + name + "\" must have " + std::to_string(components) +
                " components and one tuple per point (has " +
                std::to_string(a->GetNumberOfComponents()) + " x " +
                std::to_string(a->GetNumberOfTuples()) + ", for " + std::to_string(np) +
                " points)");
  out.resize(static_cast<size_t>(np) * components);
  for (vtkIdType i = 0; i < np; ++i) {
    int nan = 0, finite = 0;
    for (int c = 0; c < components; ++c) {
      const double v = a->GetComponent(i, c);
      out[static_cast<size_t>(i) * components + c] = v;
      nan += std::isnan(v);
      finite += std::isfinite(v);
    }
    if (nan != components && finite != components)
      throw Error(path + ": point data \"" + name + "\" of point " + std::to_string(i) +
                  " is neither all finite nor all NaN (all NaN marks a vertex without a smooth "
                  "normal)");
  }
}

vtkSmartPointer<vtkUnsignedCharArray> boundary_names_array(const SpaceMesh& mesh) {
  return text_array("boundary_names", nlohmann::json(mesh.boundary_names).dump());
}

// Shortest text for a value read from a file ("5", "0.5", "nan"), for messages.
std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The unsigned integer of every `name="..."` attribute in `xml`.
std::vector<uint64_t> attribute_values(const std::string& xml, const std::string& name) {
  std::vector<uint64_t> values;
  const std::string key = name + "=\"";
  for (size_t at = xml.find(key); at != std::string::npos; at = xml.find(key, at + 1)) {
    const char* begin = xml.c_str() + at + key.size();
    char* end = nullptr;
    const unsigned long long v = std::strtoull(begin, &end, 10);
    // A sign or a huge value is left for VTK to reject; it is clamped here so it is refused.
    values.push_back(*begin == '-' ? UINT64_MAX : static_cast<uint64_t>(v));
  }
  return values;
}

// VTK sizes its arrays from counts in the XML (NumberOfPoints, NumberOfCells, NumberOfTuples) and,
// for compressed data, from the block count at the start of each array, before it reads any data:
// a few corrupt bytes make it allocate gigabytes (tests/fuzz found one asking for 3.4 GB). No
// genuine file declares more than it holds, so the counts are bounded by the file size first: a
// point or a cell takes at least a byte even compressed, zlib never exceeds 1032:1, and each
// compressed block has a size entry in the header.
void check_declared_sizes(const std::string& path) {
  std::error_code ec;
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read its size: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  std::string xml;  // everything before the appended data
  size_t appended = std::string::npos;
  for (std::string chunk(1 << 20, '\0'); in;) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    xml.append(chunk.data(), static_cast<size_t>(in.gcount()));
    appended = xml.find("<AppendedData",
                        xml.size() > chunk.size() + 13 ? xml.size() - chunk.size() - 13 : 0);
    if (appended != std::string::npos) break;
  }
  auto refuse = [&](const std::string& what, uint64_t value, uint64_t bound) {
    throw Error(path + ": declares " + what + " " + std::to_string(value) +
                ", more than a file of " + std::to_string(file_size) + " bytes can hold (at most " +
                std::to_string(bound) + ")");
  };
  // VTK dereferences null arrays for elements it does not expect where it looks for arrays
  // (tests/fuzz: a "<DaArray" in a Piece), so the element structure is checked first: known
  // names, arrays only inside the five array containers, every end tag matching its start.
  static const std::set<std::string> kElements = {"VTKFile",        "UnstructuredGrid",
                                                  "Piece",          "PointData",
                                                  "CellData",       "FieldData",
                                                  "Points",         "Cells",
                                                  "DataArray",      "Array",
                                                  "InformationKey", "Value",
                                                  "Information",    "AppendedData"};
  static const std::set<std::string> kArrayParents = {"PointData", "CellData", "FieldData",
                                                      "Points", "Cells"};
  std::vector<std::string> open_elements;
  for (size_t at = xml.find('<'); at != std::string::npos && at < appended;
       at = xml.find('<', at + 1)) {
    if (xml.compare(at, 2, "<?") == 0 || xml.compare(at, 4, "<!--") == 0) continue;
    const bool closing = xml.compare(at, 2, "</") == 0;
    const size_t name_begin = at + (closing ? 2 : 1);
    const size_t name_end = xml.find_first_of(" \t\r\n/>", name_begin);
    const std::string name = xml.substr(
        name_begin, name_end == std::string::npos ? std::string::npos : name_end - name_begin);
    if (!kElements.count(name))
      throw Error(path + ": unexpected XML element <" + (closing ? "/" : "") + name.substr(0, 40) +
                  "> for a VTK unstructured grid");
    if (closing) {
      if (open_elements.empty() || open_elements.back() != name)
        throw Error(path + ": </" + name + "> does not close " +
                    (open_elements.empty() ? std::string("any element")
                                           : "<" + open_elements.back() + ">"));
      open_elements.pop_back();
      continue;
    }
    if ((name == "DataArray" || name == "Array") &&
        (open_elements.empty() || !kArrayParents.count(open_elements.back())))
      throw Error(path + ": a <" + name +
                  "> outside PointData, CellData, FieldData, Points or Cells");
    const size_t tag_end = xml.find('>', at);
    if (tag_end == std::string::npos) break;  // VTK reports the truncated tag
    if (name == "DataArray") {
      // VTK dereferences a null array for a missing or unknown type (tests/fuzz: "UINt8", and
      // an attribute spelled "typE").
      static const std::set<std::string> kTypes = {
          "Int8",   "UInt8",   "Int16",   "UInt16", "Int32", "UInt32", "Int64",
          "UInt64", "Float32", "Float64", "String", "Bit",   "Char",   "IdType"};
      const std::string tag = xml.substr(at, tag_end - at);
      const size_t type_at = tag.find(" type=\"");
      const size_t type_end = type_at == std::string::npos ? type_at : tag.find('"', type_at + 7);
      const std::string type =
          type_end == std::string::npos ? "" : tag.substr(type_at + 7, type_end - type_at - 7);
      if (!kTypes.count(type))
        throw Error(path + ": a DataArray has " +
                    (type_at == std::string::npos ? std::string("no type attribute")
                                                  : "the unknown type \"" + type + "\""));
    }
    if (xml[tag_end - 1] != '/') open_elements.push_back(name);
  }
  for (const char* name : {"NumberOfPoints", "NumberOfCells"})
    for (uint64_t v : attribute_values(xml, name))
      if (v > file_size) refuse(name, v, file_size);
  const uint64_t max_tuples = file_size > UINT64_MAX / 1032 ? UINT64_MAX : 1032 * file_size;
  for (uint64_t v : attribute_values(xml, "NumberOfTuples"))
    if (v > max_tuples) refuse("NumberOfTuples", v, max_tuples);
  if (appended == std::string::npos || xml.find("compressor=\"") == std::string::npos) return;
  // Raw appended data starts after the first '_' following <AppendedData ...>; each array's
  // offset attribute is relative to it and begins with its block count.
  const size_t open_end = xml.find('>', appended);
  if (open_end == std::string::npos) return;  // VTK reports the broken element
  in.clear();
  in.seekg(static_cast<std::streamoff>(open_end + 1));
  // Only whitespace may come before the '_'. On anything else VTK warns, guesses a different
  // start and reads its block counts from there (tests/fuzz: a 3.4 GB allocation), so such a
  // file is refused rather than measured from where VTK would not look.
  for (char c = 0;;) {
    if (!in.get(c)) return;  // VTK reports the missing data
    if (c == '_') break;
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      char shown[8];
      std::snprintf(
          shown, sizeof shown, std::isprint(static_cast<unsigned char>(c)) ? "'%c'" : "0x%02x",
          std::isprint(static_cast<unsigned char>(c)) ? c : static_cast<unsigned char>(c));
      throw Error(path + ": the appended data does not start with '_' (found " + shown +
                  " first); the file is corrupt");
    }
  }
  const uint64_t data_start = static_cast<uint64_t>(in.tellg());
  const int word = xml.find("header_type=\"UInt64\"") != std::string::npos ? 8 : 4;
  for (uint64_t offset : attribute_values(xml.substr(0, appended), "offset")) {
    if (offset >= file_size - std::min(file_size, data_start)) continue;  // VTK reports it
    in.clear();
    in.seekg(static_cast<std::streamoff>(data_start + offset));
    unsigned char bytes[8] = {};
    if (!in.read(reinterpret_cast<char*>(bytes), word)) continue;
    const bool big_endian = xml.find("byte_order=\"BigEndian\"") != std::string::npos;
    uint64_t blocks = 0;
    for (int n = 0; n < word; ++n) blocks = (blocks << 8) | bytes[big_endian ? n : word - 1 - n];
    if (blocks > file_size / static_cast<uint64_t>(word))
      refuse("a compressed array of blocks", blocks, file_size / static_cast<uint64_t>(word));
  }
}

}  // namespace

void detail::check_vtu_before_parse(const std::string& path) {
  check_declared_sizes(path);
}

namespace {

// Gluing (docs/gluing.md): point data "glued_vertex" (each point's representative) is what the
// reader restores; cell data "glued_neighbor" (per local face, the cell across a glued face, or
// -1) spells the face pairing out for ParaView and is checked against it on reading.
void add_gluing_arrays(const SpaceMesh& mesh, vtkUnstructuredGrid* grid) {
  auto glued = make<vtkIntArray>();
  glued->SetName("glued_vertex");
  glued->SetNumberOfTuples(static_cast<vtkIdType>(mesh.glued_vertex.size()));
  for (size_t v = 0; v < mesh.glued_vertex.size(); ++v)
    glued->SetValue(static_cast<vtkIdType>(v), mesh.glued_vertex[v]);
  grid->GetPointData()->AddArray(glued);
  auto across = make<vtkIntArray>();
  across->SetName("glued_neighbor");
  across->SetNumberOfComponents(4);
  across->SetNumberOfTuples(static_cast<vtkIdType>(mesh.tets.size()));
  across->Fill(-1);
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int f = 0; f < 4; ++f)
      if (is_glued_face(mesh, static_cast<int32_t>(t), f))
        across->SetComponent(static_cast<vtkIdType>(t), f, mesh.neighbors[t][f]);
  grid->GetCellData()->AddArray(across);
}

void read_gluing(vtkUnstructuredGrid* grid, const std::string& path, SpaceMesh& mesh) {
  vtkDataArray* glued = grid->GetPointData()->GetArray("glued_vertex");
  if (!glued) return;
  const vtkIdType np = grid->GetNumberOfPoints();
  if (glued->GetNumberOfComponents() != 1 || glued->GetNumberOfTuples() != np)
    throw Error(path + ": point data \"glued_vertex\" must have 1 component per point");
  mesh.glued_vertex.resize(static_cast<size_t>(np));
  for (vtkIdType v = 0; v < np; ++v) {
    const double g = glued->GetComponent(v, 0);
    if (!(g >= 0) || g >= static_cast<double>(np) || g != std::floor(g))
      throw Error(path + ": point data \"glued_vertex\" of point " + std::to_string(v) + " is " +
                  number_text(g) + ", not a point index");
    mesh.glued_vertex[v] = static_cast<int32_t>(g);
  }
  for (vtkIdType v = 0; v < np; ++v)
    if (mesh.glued_vertex[mesh.glued_vertex[v]] != mesh.glued_vertex[v])
      throw Error(path + ": point data \"glued_vertex\" glues point " + std::to_string(v) +
                  " to point " + std::to_string(mesh.glued_vertex[v]) +
                  ", which is not its own representative");
}

void check_glued_neighbors(vtkUnstructuredGrid* grid, const std::string& path,
                           const SpaceMesh& mesh) {
  vtkDataArray* across = grid->GetCellData()->GetArray("glued_neighbor");
  if (!across) return;
  if (across->GetNumberOfComponents() != 4 ||
      across->GetNumberOfTuples() != static_cast<vtkIdType>(mesh.tets.size()))
    throw Error(path + ": cell data \"glued_neighbor\" must have 4 components per cell");
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      const double stored = across->GetComponent(static_cast<vtkIdType>(t), f);
      const double found =
          is_glued_face(mesh, static_cast<int32_t>(t), f) ? mesh.neighbors[t][f] : -1;
      if (stored != found)
        throw Error(path + ": cell data \"glued_neighbor\" of cell " + std::to_string(t) +
                    " face " + std::to_string(f) + " is " + number_text(stored) +
                    " but \"glued_vertex\" glues that face to " + number_text(found));
    }
}

}  // namespace

void write_vtu(const SpaceMesh& mesh, const std::string& path, const VtuWriteOptions& options) {
  if (options.progress) options.progress("building arrays", -1);
  auto grid = make<vtkUnstructuredGrid>();
  grid->SetPoints(chart_points(mesh));
  auto cells = make<vtkCellArray>();
  cells->AllocateExact(static_cast<vtkIdType>(mesh.tets.size()),
                       static_cast<vtkIdType>(4 * mesh.tets.size()));
  for (const Tet& t : mesh.tets) {
    const vtkIdType ids[4] = {t[0], t[1], t[2], t[3]};
    cells->InsertNextCell(4, ids);
  }
  grid->SetCells(VTK_TETRA, cells);

  // A metric space has no embedding: its points are the chart and its geometry the edge lengths.
  if (mesh.has_embedding()) {
    grid->GetPointData()->AddArray(embedding_array(mesh));
    auto w = make<vtkDoubleArray>();
    w->SetName("w");
    w->SetNumberOfTuples(static_cast<vtkIdType>(mesh.embedding.size()));
    for (size_t i = 0; i < mesh.embedding.size(); ++i)
      w->SetValue(static_cast<vtkIdType>(i), mesh.embedding[i][3]);
    grid->GetPointData()->AddArray(w);
  }
  if (mesh.has_edge_lengths()) {
    // Six lengths per tet in VTK's edge order (kTetEdgeVertices), and for ParaView the
    // determinant of each tet's chart metric (from its lengths), which shows where the chart
    // is stretched.
    auto lengths = make<vtkDoubleArray>();
    lengths->SetName("edge_lengths");
    lengths->SetNumberOfComponents(6);
    lengths->SetNumberOfTuples(static_cast<vtkIdType>(mesh.edge_lengths.size()));
    auto det = make<vtkDoubleArray>();
    det->SetName("metric_det");
    det->SetNumberOfTuples(static_cast<vtkIdType>(mesh.edge_lengths.size()));
    for (size_t t = 0; t < mesh.edge_lengths.size() && t < mesh.tets.size(); ++t) {
      lengths->SetTypedTuple(static_cast<vtkIdType>(t), mesh.edge_lengths[t].data());
      const Tet& v = mesh.tets[t];
      const MetricComponents g =
          tet_chart_metric({mesh.chart[v[0]], mesh.chart[v[1]], mesh.chart[v[2]], mesh.chart[v[3]]},
                           mesh.edge_lengths[t]);
      det->SetValue(static_cast<vtkIdType>(t), g[0] * (g[3] * g[5] - g[4] * g[4]) -
                                                   g[1] * (g[1] * g[5] - g[4] * g[2]) +
                                                   g[2] * (g[1] * g[4] - g[3] * g[2]));
    }
    grid->GetCellData()->AddArray(lengths);
    grid->GetCellData()->AddArray(det);
  }
  if (!mesh.vertex_normals.empty()) grid->GetPointData()->AddArray(normal_array(mesh));
  if (!mesh.vertex_jacobians.empty()) grid->GetPointData()->AddArray(jacobian_array(mesh));

  // Boundary ids per local face: lets a .vtu alone carry the tagged boundary.
  auto face_ids = make<vtkIntArray>();
  face_ids->SetName("face_boundary_id");
  face_ids->SetNumberOfComponents(4);
  face_ids->SetNumberOfTuples(static_cast<vtkIdType>(mesh.tets.size()));
  face_ids->Fill(-1);
  for (const BoundaryFace& f : mesh.boundary_faces)
    if (f.tet >= 0 && f.local_face >= 0) face_ids->SetComponent(f.tet, f.local_face, f.boundary_id);
  grid->GetCellData()->AddArray(face_ids);
  if (!mesh.glued_vertex.empty()) add_gluing_arrays(mesh, grid);

  if (options.write_quality) {
    auto ratio = make<vtkDoubleArray>();
    ratio->SetName("radius_edge_ratio");
    auto dihedral = make<vtkDoubleArray>();
    dihedral->SetName("min_dihedral_deg");
    ratio->SetNumberOfTuples(static_cast<vtkIdType>(mesh.tets.size()));
    dihedral->SetNumberOfTuples(static_cast<vtkIdType>(mesh.tets.size()));
    const std::vector<TetQuality> qualities = all_tet_qualities(mesh);  // in parallel
    for (size_t t = 0; t < mesh.tets.size(); ++t) {
      ratio->SetValue(static_cast<vtkIdType>(t), qualities[t].radius_edge_ratio);
      dihedral->SetValue(static_cast<vtkIdType>(t), qualities[t].min_dihedral_deg);
    }
    grid->GetCellData()->AddArray(ratio);
    grid->GetCellData()->AddArray(dihedral);
  }

  vtkFieldData* fd = grid->GetFieldData();
  fd->AddArray(text_array("space", mesh.metadata.space));
  fd->AddArray(text_array("parameters", nlohmann::json(mesh.metadata.parameters).dump()));
  fd->AddArray(text_array("options", nlohmann::json(mesh.metadata.options).dump()));
  fd->AddArray(text_array("spec", mesh.metadata.spec_toml));
  fd->AddArray(boundary_names_array(mesh));
  if (auto metric = mesh.metadata.options.find("metric"); metric != mesh.metadata.options.end())
    fd->AddArray(text_array("metric", metric->second));
  if (!mesh.prisms.prism_vertices.empty()) {
    auto prism_id = make<vtkIntArray>();
    prism_id->SetName("prism_id");
    prism_id->SetNumberOfTuples(static_cast<vtkIdType>(mesh.prisms.tet_prism.size()));
    for (size_t t = 0; t < mesh.prisms.tet_prism.size(); ++t)
      prism_id->SetValue(static_cast<vtkIdType>(t), mesh.prisms.tet_prism[t]);
    grid->GetCellData()->AddArray(prism_id);
    auto prisms = make<vtkIntArray>();
    prisms->SetName("prism_vertices");
    prisms->SetNumberOfComponents(6);
    prisms->SetNumberOfTuples(static_cast<vtkIdType>(mesh.prisms.prism_vertices.size()));
    for (size_t p = 0; p < mesh.prisms.prism_vertices.size(); ++p)
      for (int k = 0; k < 6; ++k)
        prisms->SetComponent(static_cast<vtkIdType>(p), k, mesh.prisms.prism_vertices[p][k]);
    fd->AddArray(prisms);
  }

  auto writer = make<vtkXMLUnstructuredGridWriter>();
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary, not base64
  if (options.compress)
    writer->SetCompressorTypeToZLib();
  else
    writer->SetCompressorTypeToNone();
  write_atomically_with(writer, path, options.progress);
}

SpaceMesh read_vtu(const std::string& path) {
  return read_vtu(path, {});
}

SpaceMesh read_vtu(const std::string& path, const std::function<void(double)>& progress) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  {
    std::ifstream probe(path, std::ios::binary);
    char head[6] = {};
    probe.read(head, 5);
    if (std::string(head, 5) != "<?xml" && std::string(head, 5).rfind("<VTK", 0) != 0)
      throw Error(path + ": not a VTK XML file (it does not start with '<?xml')");
  }
  check_declared_sizes(path);
  auto reader = make<vtkXMLUnstructuredGridReader>();
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(reader);
  // The XML parser is made inside the reader; its errors reach the collector through this.
  reader->SetParserErrorObserver(errors);
  auto progress_observer = vtkSmartPointer<vtkCallbackCommand>::New();
  progress_observer->SetClientData(const_cast<std::function<void(double)>*>(&progress));
  progress_observer->SetCallback([](vtkObject* caller, unsigned long, void* client, void*) {
    (*static_cast<std::function<void(double)>*>(client))(
        static_cast<vtkAlgorithm*>(caller)->GetProgress());
  });
  if (progress) reader->AddObserver(vtkCommand::ProgressEvent, progress_observer);
  if (!reader->CanReadFile(path.c_str()))
    throw Error(path + ": not a VTK XML unstructured grid (.vtu)");
  reader->SetFileName(path.c_str());
  // A corrupt offsets array makes VTK ask for exabytes; the failed allocation is the file's fault.
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw Error(path + ": VTK could not allocate the arrays this file declares (corrupt sizes?)" +
                (errors->messages.empty() ? std::string() : ": " + errors->messages));
  }
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!errors->messages.empty() || !grid)
    throw Error(path + ": VTK could not read it: " + errors->messages);
  // A 2D space-mesh (io/vtu_2d_io.h) is a valid .vtu but not this command's input.
  if (auto* dim = vtkIntArray::SafeDownCast(
          grid->GetFieldData() ? grid->GetFieldData()->GetAbstractArray("dim") : nullptr))
    if (dim->GetNumberOfValues() == 1 && dim->GetValue(0) == 2)
      throw Error(path +
                  ": is a 2D space-mesh (field data dim = 2: triangles embedded in R^3), but this "
                  "command takes a 3D space-mesh");

  SpaceMesh mesh;
  const vtkIdType np = grid->GetNumberOfPoints();
  const vtkIdType nc = grid->GetNumberOfCells();
  if (np == 0 || nc == 0) throw Error(path + ": the grid has no points or no cells");
  mesh.chart.resize(np);
  for (vtkIdType i = 0; i < np; ++i) {
    grid->GetPoint(i, mesh.chart[i].data());
    for (double c : mesh.chart[i])
      if (!std::isfinite(c))
        throw Error(path + ": point " + std::to_string(i) + " has a non-finite coordinate");
  }
  // Edge lengths (a metric space) stand in for the embedding; with neither there is no geometry.
  vtkDataArray* lengths = grid->GetCellData()->GetArray("edge_lengths");
  if (lengths) {
    if (lengths->GetNumberOfComponents() != 6 || lengths->GetNumberOfTuples() != nc)
      throw Error(path +
                  ": cell data \"edge_lengths\" must have 6 components and one tuple per "
                  "cell (has " +
                  std::to_string(lengths->GetNumberOfComponents()) + " x " +
                  std::to_string(lengths->GetNumberOfTuples()) + ")");
    mesh.edge_lengths.resize(nc);
    for (vtkIdType c = 0; c < nc; ++c) {
      lengths->GetTuple(c, mesh.edge_lengths[c].data());
      for (int e = 0; e < 6; ++e)
        if (!std::isfinite(mesh.edge_lengths[c][e]) || !(mesh.edge_lengths[c][e] > 0))
          throw Error(path + ": \"edge_lengths\" of cell " + std::to_string(c) + ", edge " +
                      std::to_string(e) + " is " + std::to_string(mesh.edge_lengths[c][e]) +
                      " (lengths must be finite and > 0)");
    }
  }
  vtkDataArray* emb = grid->GetPointData()->GetArray("embedding");
  if (!emb && !lengths)
    throw Error(path +
                ": point data array \"embedding\" is missing (and there is no cell data "
                "\"edge_lengths\" to give the geometry instead)");
  if (emb && (emb->GetNumberOfComponents() != 4 || emb->GetNumberOfTuples() != np))
    throw Error(path + ": \"embedding\" must have 4 components and one tuple per point (has " +
                std::to_string(emb->GetNumberOfComponents()) + " x " +
                std::to_string(emb->GetNumberOfTuples()) + ")");
  mesh.embedding.resize(emb ? np : 0);
  for (vtkIdType i = 0; emb && i < np; ++i) {
    emb->GetTuple(i, mesh.embedding[i].data());
    for (double c : mesh.embedding[i])
      if (!std::isfinite(c))
        throw Error(path + ": \"embedding\" of point " + std::to_string(i) + " is not finite");
  }
  // The viewers' copy of w is kept as read, so that the checks can compare it with the embedding.
  if (vtkDataArray* w = grid->GetPointData()->GetArray("w")) {
    mesh.stored_w.resize(static_cast<size_t>(w->GetNumberOfTuples()));
    for (vtkIdType i = 0; i < w->GetNumberOfTuples(); ++i) mesh.stored_w[i] = w->GetComponent(i, 0);
  }
  std::vector<double> values;
  read_smooth_array(grid, path, "normal", 4, values);
  mesh.vertex_normals.resize(values.size() / 4);
  for (size_t i = 0; i < mesh.vertex_normals.size(); ++i)
    std::copy_n(values.begin() + 4 * i, 4, mesh.vertex_normals[i].begin());
  values.clear();
  read_smooth_array(grid, path, "jacobian", 12, values);
  mesh.vertex_jacobians.resize(values.size() / 12);
  for (size_t i = 0; i < mesh.vertex_jacobians.size(); ++i)
    for (int column = 0; column < 3; ++column)
      std::copy_n(values.begin() + 12 * i + 4 * column, 4,
                  mesh.vertex_jacobians[i][column].begin());
  mesh.tets.resize(nc);
  for (vtkIdType c = 0; c < nc; ++c) {
    if (grid->GetCellType(c) != VTK_TETRA)
      throw Error(path + ": cell " + std::to_string(c) + " has VTK cell type " +
                  std::to_string(grid->GetCellType(c)) + "; only VTK_TETRA (10) is supported");
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, n, ids);
    if (n != 4) throw Error(path + ": cell " + std::to_string(c) + " does not have 4 points");
    for (int k = 0; k < 4; ++k) {
      if (ids[k] < 0 || ids[k] >= np)
        throw Error(path + ": cell " + std::to_string(c) + " names point " +
                    std::to_string(ids[k]) + ", which does not exist");
      mesh.tets[c][k] = static_cast<int32_t>(ids[k]);
    }
  }

  vtkFieldData* fd = grid->GetFieldData();
  mesh.metadata.space = field_text(fd, "space");
  mesh.metadata.spec_toml = field_text(fd, "spec");
  try {
    const std::string names = field_text(fd, "boundary_names");
    if (!names.empty())
      mesh.boundary_names = nlohmann::json::parse(names).get<std::vector<std::string>>();
    const std::string params = field_text(fd, "parameters");
    if (!params.empty())
      mesh.metadata.parameters = nlohmann::json::parse(params).get<std::map<std::string, double>>();
    const std::string opts = field_text(fd, "options");
    if (!opts.empty())
      mesh.metadata.options = nlohmann::json::parse(opts).get<std::map<std::string, std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(path +
                ": field data \"boundary_names\", \"parameters\" or \"options\" is not "
                "the JSON spacemesh writes: " +
                std::string(e.what()));
  }
  if (mesh.boundary_names.empty()) mesh.boundary_names.push_back("boundary");
  if (const std::string metric = field_text(fd, "metric"); !metric.empty())
    mesh.metadata.options["metric"] = metric;

  read_gluing(grid, path, mesh);
  compute_neighbors(mesh);
  check_glued_neighbors(grid, path, mesh);
  // Boundary tags from "face_boundary_id", when present; otherwise every face gets id 0.
  vtkDataArray* face_ids = grid->GetCellData()->GetArray("face_boundary_id");
  if (face_ids && (face_ids->GetNumberOfComponents() != 4 || face_ids->GetNumberOfTuples() != nc))
    throw Error(path + ": cell data \"face_boundary_id\" must have 4 components per cell");
  rebuild_boundary_faces(mesh, 0);
  if (face_ids) {
    for (BoundaryFace& f : mesh.boundary_faces) {
      const double id = face_ids->GetComponent(f.tet, f.local_face);
      if (!(id >= 0) || id >= static_cast<double>(mesh.boundary_names.size()))
        throw Error(path + ": boundary face " + std::to_string(f.local_face) + " of cell " +
                    std::to_string(f.tet) + " has boundary id " + number_text(id) +
                    ", but there are " + std::to_string(mesh.boundary_names.size()) +
                    " boundary names");
      f.boundary_id = static_cast<int32_t>(id);
    }
  }
  vtkDataArray* prism_id = grid->GetCellData()->GetArray("prism_id");
  auto* prisms = vtkIntArray::SafeDownCast(fd ? fd->GetAbstractArray("prism_vertices") : nullptr);
  if (prism_id && prisms && prisms->GetNumberOfComponents() == 6 &&
      prism_id->GetNumberOfTuples() == nc) {
    mesh.prisms.tet_prism.resize(nc);
    for (vtkIdType c = 0; c < nc; ++c)
      mesh.prisms.tet_prism[c] = static_cast<int32_t>(prism_id->GetComponent(c, 0));
    mesh.prisms.prism_vertices.resize(prisms->GetNumberOfTuples());
    for (vtkIdType p = 0; p < prisms->GetNumberOfTuples(); ++p)
      for (int k = 0; k < 6; ++k)
        mesh.prisms.prism_vertices[p][k] = prisms->GetTypedComponent(p, k);
  }
  return mesh;
}

void write_boundary_vtp(const SpaceMesh& mesh, const std::string& path) {
  auto poly = make<vtkPolyData>();
  poly->SetPoints(chart_points(mesh));
  auto tris = make<vtkCellArray>();
  auto ids = make<vtkIntArray>();
  ids->SetName("boundary_id");
  for (const BoundaryFace& f : mesh.boundary_faces) {
    const vtkIdType v[3] = {f.vertices[0], f.vertices[1], f.vertices[2]};
    tris->InsertNextCell(3, v);
    ids->InsertNextValue(f.boundary_id);
  }
  poly->SetPolys(tris);
  poly->GetCellData()->AddArray(ids);
  if (mesh.has_embedding()) poly->GetPointData()->AddArray(embedding_array(mesh));
  poly->GetFieldData()->AddArray(boundary_names_array(mesh));
  poly->GetFieldData()->AddArray(text_array("space", mesh.metadata.space));
  auto writer = make<vtkXMLPolyDataWriter>();
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  write_atomically_with(writer, path);
}

}  // namespace spacemesh
