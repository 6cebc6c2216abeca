// 2D space-meshes and their geodesics through VTK's XML writers and readers.
#include "spacemesh/io/vtu_2d_io.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"
#include "vtk_errors.h"
#include "vtk_xml_helpers.h"
#include "vtu_checks.h"

namespace spacemesh {

namespace {

// Raw appended binary, uncompressed, as write_vtu writes by default.
void write_with(vtkXMLWriter* writer, const std::string& path) {
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToNone();
  write_atomically_with(writer, path);
}

}  // namespace

void write_vtu_2d(const SpaceMesh2D& mesh, const std::string& path) {
  auto grid = make<vtkUnstructuredGrid>();
  auto points = make<vtkPoints>();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.embedding.size()));
  auto chart = make<vtkDoubleArray>();
  chart->SetName("chart");
  chart->SetNumberOfComponents(2);
  chart->SetNumberOfTuples(static_cast<vtkIdType>(mesh.chart.size()));
  for (size_t i = 0; i < mesh.embedding.size(); ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), mesh.embedding[i].data());
    chart->SetTypedTuple(static_cast<vtkIdType>(i), mesh.chart[i].data());
  }
  grid->SetPoints(points);
  grid->GetPointData()->AddArray(chart);
  if (!mesh.normals.empty() && !mesh.jacobians.empty()) {
    // The smooth surface, for the smooth geodesics (SpaceMesh2D::normals, ::jacobians).
    auto normal = make<vtkDoubleArray>();
    normal->SetName("normal");
    normal->SetNumberOfComponents(3);
    auto jacobian = make<vtkDoubleArray>();
    jacobian->SetName("jacobian");
    jacobian->SetNumberOfComponents(6);
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
      normal->InsertNextTypedTuple(mesh.normals[i].data());
      const auto& j = mesh.jacobians[i];
      const double six[6] = {j[0][0], j[0][1], j[0][2], j[1][0], j[1][1], j[1][2]};
      jacobian->InsertNextTypedTuple(six);
    }
    grid->GetPointData()->AddArray(normal);
    grid->GetPointData()->AddArray(jacobian);
  }
  auto cells = make<vtkCellArray>();
  auto boundary = make<vtkIntArray>();
  boundary->SetName("edge_boundary_id");
  boundary->SetNumberOfComponents(3);
  boundary->SetNumberOfTuples(static_cast<vtkIdType>(mesh.triangles.size()));
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const vtkIdType ids[3] = {mesh.triangles[t][0], mesh.triangles[t][1], mesh.triangles[t][2]};
    cells->InsertNextCell(3, ids);
    for (int e = 0; e < 3; ++e)
      boundary->SetComponent(static_cast<vtkIdType>(t), e, mesh.edge_boundary[t][e]);
  }
  grid->SetCells(VTK_TRIANGLE, cells);
  grid->GetCellData()->AddArray(boundary);
  vtkFieldData* fd = grid->GetFieldData();
  auto dim = make<vtkIntArray>();
  dim->SetName("dim");
  dim->InsertNextValue(2);
  fd->AddArray(dim);
  fd->AddArray(text_array("space", mesh.space));
  fd->AddArray(text_array("parameters", nlohmann::json(mesh.parameters).dump()));
  fd->AddArray(text_array("boundary_names", nlohmann::json(mesh.boundary_names).dump()));
  auto max_edge = make<vtkDoubleArray>();
  max_edge->SetName("max_edge");
  max_edge->InsertNextValue(mesh.max_edge);
  fd->AddArray(max_edge);
  if (mesh.period[0] > 0 || mesh.period[1] > 0) {
    // Only a periodic chart (the torus) has it; files without it read as not periodic.
    auto period = make<vtkDoubleArray>();
    period->SetName("period");
    period->InsertNextValue(mesh.period[0]);
    period->InsertNextValue(mesh.period[1]);
    fd->AddArray(period);
  }
  auto writer = make<vtkXMLUnstructuredGridWriter>();
  writer->SetInputData(grid);
  write_with(writer, path);
}

bool is_vtu_2d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  // The XML header (everything before the appended data) names every array; a few kB for the
  // files spacemesh writes, so 1 MB is ample.
  std::string head(1 << 20, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.rfind("<?xml", 0) != 0 && head.rfind("<VTK", 0) != 0) return false;
  const size_t appended = head.find("<AppendedData");
  if (appended != std::string::npos) head.resize(appended);
  const size_t field = head.find("<FieldData>");
  return field != std::string::npos && head.find("Name=\"dim\"", field) != std::string::npos;
}

SpaceMesh2D read_vtu_2d(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  // VTK crashes or allocates without bound on some corrupt files; the 3D reader's guards first.
  detail::check_vtu_before_parse(path);
  auto reader = make<vtkXMLUnstructuredGridReader>();
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(reader);
  reader->SetParserErrorObserver(errors);
  if (!reader->CanReadFile(path.c_str()))
    throw Error(path + ": not a VTK XML unstructured grid (.vtu)");
  reader->SetFileName(path.c_str());
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw Error(path + ": VTK could not allocate the arrays this file declares (corrupt sizes?)");
  }
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!errors->messages.empty() || !grid)
    throw Error(path + ": VTK could not read it: " + errors->messages);
  vtkFieldData* fd = grid->GetFieldData();
  auto* dim = vtkIntArray::SafeDownCast(fd ? fd->GetAbstractArray("dim") : nullptr);
  if (!dim || dim->GetNumberOfValues() != 1)
    throw Error(path +
                ": is not a 2D space-mesh (no field data \"dim\"; a 3D space-mesh has "
                "tetrahedra over a 3D chart): give it to the 3D commands");
  if (dim->GetValue(0) != 2)
    throw Error(path + ": field data \"dim\" is " + std::to_string(dim->GetValue(0)) +
                "; a 2D space-mesh has dim = 2");

  SpaceMesh2D mesh;
  const vtkIdType np = grid->GetNumberOfPoints();
  const vtkIdType nc = grid->GetNumberOfCells();
  if (np == 0 || nc == 0) throw Error(path + ": the grid has no points or no cells");
  vtkDataArray* chart = grid->GetPointData()->GetArray("chart");
  if (!chart || chart->GetNumberOfComponents() != 2 || chart->GetNumberOfTuples() != np)
    throw Error(path + ": point data \"chart\" must exist with 2 components per point");
  mesh.chart.resize(np);
  mesh.embedding.resize(np);
  for (vtkIdType i = 0; i < np; ++i) {
    grid->GetPoint(i, mesh.embedding[i].data());
    chart->GetTuple(i, mesh.chart[i].data());
    for (double c : {mesh.chart[i][0], mesh.chart[i][1], mesh.embedding[i][0], mesh.embedding[i][1],
                     mesh.embedding[i][2]})
      if (!std::isfinite(c))
        throw Error(path + ": point " + std::to_string(i) + " has a non-finite coordinate");
  }
  vtkDataArray* boundary = grid->GetCellData()->GetArray("edge_boundary_id");
  if (!boundary || boundary->GetNumberOfComponents() != 3 || boundary->GetNumberOfTuples() != nc)
    throw Error(path + ": cell data \"edge_boundary_id\" must exist with 3 components per cell");
  mesh.triangles.resize(nc);
  mesh.edge_boundary.resize(nc);
  for (vtkIdType c = 0; c < nc; ++c) {
    if (grid->GetCellType(c) != VTK_TRIANGLE)
      throw Error(path + ": cell " + std::to_string(c) + " has VTK cell type " +
                  std::to_string(grid->GetCellType(c)) +
                  "; a 2D space-mesh has only VTK_TRIANGLE (5)");
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, n, ids);
    for (int k = 0; k < 3; ++k) {
      if (ids[k] < 0 || ids[k] >= np)
        throw Error(path + ": cell " + std::to_string(c) + " names point " +
                    std::to_string(ids[k]) + ", which does not exist");
      mesh.triangles[c][k] = static_cast<int32_t>(ids[k]);
      const double id = boundary->GetComponent(c, k);
      if (!(id >= -1) || id != std::floor(id) || id > 1e6)
        throw Error(path + ": \"edge_boundary_id\" of cell " + std::to_string(c) + " is " +
                    std::to_string(id));
      mesh.edge_boundary[c][k] = static_cast<int32_t>(id);
    }
  }
  try {
    mesh.space = field_text(fd, "space");
    const std::string names = field_text(fd, "boundary_names");
    if (!names.empty())
      mesh.boundary_names = nlohmann::json::parse(names).get<std::vector<std::string>>();
    const std::string params = field_text(fd, "parameters");
    if (!params.empty())
      mesh.parameters = nlohmann::json::parse(params).get<std::map<std::string, double>>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": field data \"boundary_names\" or \"parameters\" is not the JSON " +
                "spacemesh writes: " + std::string(e.what()));
  }
  {
    // Optional: files without them (an older file) walk with estimated normals.
    vtkPointData* pd = grid->GetPointData();
    auto* normal = vtkDoubleArray::SafeDownCast(pd->GetAbstractArray("normal"));
    auto* jacobian = vtkDoubleArray::SafeDownCast(pd->GetAbstractArray("jacobian"));
    if (normal && jacobian) {
      if (normal->GetNumberOfComponents() != 3 || jacobian->GetNumberOfComponents() != 6 ||
          normal->GetNumberOfTuples() != np || jacobian->GetNumberOfTuples() != np)
        throw Error(path +
                    ": point data \"normal\" must be 3 and \"jacobian\" 6 doubles per point");
      for (vtkIdType i = 0; i < np; ++i) {
        double n[3], j[6];
        normal->GetTypedTuple(i, n);
        jacobian->GetTypedTuple(i, j);
        mesh.normals.push_back({n[0], n[1], n[2]});
        mesh.jacobians.push_back({Vec3{j[0], j[1], j[2]}, Vec3{j[3], j[4], j[5]}});
      }
    }
  }
  if (auto* h = vtkDoubleArray::SafeDownCast(fd->GetAbstractArray("max_edge")))
    if (h->GetNumberOfValues() == 1) mesh.max_edge = h->GetValue(0);
  if (vtkAbstractArray* a = fd->GetAbstractArray("period")) {
    auto* period = vtkDoubleArray::SafeDownCast(a);
    if (!period || period->GetNumberOfValues() != 2)
      throw Error(path + ": field data \"period\" must be 2 doubles (the chart's periods)");
    for (int d = 0; d < 2; ++d) {
      const double v = period->GetValue(d);
      if (!(v >= 0) || !std::isfinite(v))
        throw Error(path + ": field data \"period\" has " + std::to_string(v) +
                    " (a period is >= 0; 0: not periodic)");
      mesh.period[d] = v;
    }
  }
  return mesh;
}

void write_polylines_2d(const std::vector<SurfacePolyline>& lines, const std::string& path) {
  auto poly = make<vtkPolyData>();
  auto points = make<vtkPoints>();
  points->SetDataTypeToDouble();
  auto chart = make<vtkDoubleArray>();
  chart->SetName("chart");
  chart->SetNumberOfComponents(2);
  auto length = make<vtkDoubleArray>();
  length->SetName("length");
  auto ray = make<vtkIntArray>();
  ray->SetName("ray_id");
  auto cells = make<vtkCellArray>();
  for (size_t r = 0; r < lines.size(); ++r) {
    const SurfacePolyline& line = lines[r];
    std::vector<vtkIdType> ids;
    for (size_t k = 0; k < line.embedding.size(); ++k) {
      ids.push_back(points->InsertNextPoint(line.embedding[k].data()));
      chart->InsertNextTypedTuple(line.chart[k].data());
      length->InsertNextValue(line.length[k]);
      ray->InsertNextValue(static_cast<int>(r));
    }
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  poly->SetPoints(points);
  poly->SetLines(cells);
  poly->GetPointData()->AddArray(chart);
  poly->GetPointData()->AddArray(length);
  poly->GetPointData()->AddArray(ray);
  auto writer = make<vtkXMLPolyDataWriter>();
  writer->SetInputData(poly);
  write_with(writer, path);
}

}  // namespace spacemesh
