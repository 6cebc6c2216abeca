#include "spacemesh/io/objects_vtp.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"
#include "vtk_errors.h"

namespace spacemesh {

void write_objects_vtp(const ObjectSurfaces& s, const std::string& file) {
  const size_t points = s.chart.size(), objects = s.names.size();
  if (s.embedding.size() != points || s.object.size() != s.triangles.size() ||
      s.color.size() != objects)
    throw Error(file + ": object surface arrays differ in size (" + std::to_string(points) +
                " points, " + std::to_string(s.embedding.size()) + " embeddings, " +
                std::to_string(s.triangles.size()) + " triangles, " +
                std::to_string(s.object.size()) + " object ids, " + std::to_string(objects) +
                " names, " + std::to_string(s.color.size()) + " colours)");
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    for (int32_t v : s.triangles[t])
      if (v < 0 || static_cast<size_t>(v) >= points)
        throw Error(file + ": triangle " + std::to_string(t) + " names point " + std::to_string(v) +
                    " of " + std::to_string(points));
    if (s.object[t] < 0 || static_cast<size_t>(s.object[t]) >= objects)
      throw Error(file + ": triangle " + std::to_string(t) + " names object " +
                  std::to_string(s.object[t]) + " of " + std::to_string(objects));
  }
  auto vtk_points = vtkSmartPointer<vtkPoints>::New();
  vtk_points->SetDataTypeToDouble();
  auto embedding = vtkSmartPointer<vtkDoubleArray>::New();
  embedding->SetName("embedding");
  embedding->SetNumberOfComponents(4);
  for (size_t k = 0; k < points; ++k) {
    vtk_points->InsertNextPoint(s.chart[k].data());
    embedding->InsertNextTuple(s.embedding[k].data());
  }
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto object = vtkSmartPointer<vtkIntArray>::New();
  object->SetName("object");
  auto color = vtkSmartPointer<vtkUnsignedCharArray>::New();
  color->SetName("color");
  color->SetNumberOfComponents(3);
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const vtkIdType ids[3] = {s.triangles[t][0], s.triangles[t][1], s.triangles[t][2]};
    cells->InsertNextCell(3, ids);
    object->InsertNextValue(s.object[t]);
    const Vec3& c = s.color[static_cast<size_t>(s.object[t])];
    unsigned char rgb[3];
    for (int k = 0; k < 3; ++k)
      rgb[k] = static_cast<unsigned char>(std::lround(255 * std::clamp(c[k], 0.0, 1.0)));
    color->InsertNextTypedTuple(rgb);
  }
  auto names = vtkSmartPointer<vtkStringArray>::New();
  names->SetName("object_names");
  for (const std::string& name : s.names) names->InsertNextValue(name);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(vtk_points);
  poly->SetPolys(cells);
  poly->GetPointData()->AddArray(embedding);
  poly->GetCellData()->AddArray(object);
  poly->GetCellData()->AddArray(color);
  poly->GetFieldData()->AddArray(names);

  AtomicOutput output(file);
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(writer);
  writer->SetFileName(output.temp_path().c_str());
  writer->SetInputData(poly);
  if (writer->Write() != 1 || !errors->messages.empty())
    throw Error(file + ": cannot write the objects: " + errors->messages);
  output.commit();
}

}  // namespace spacemesh
