#include "spacemesh/io/path_io.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"
#include "vtk_errors.h"

namespace spacemesh {

void write_path_vtp(const GeodesicPolyline& path, const std::string& file) {
  const size_t n = path.chart.size();
  if (path.embedding.size() != n || path.length.size() != n)
    throw Error(file + ": path arrays differ in size (" + std::to_string(n) + " points, " +
                std::to_string(path.embedding.size()) + " embeddings, " +
                std::to_string(path.length.size()) + " lengths)");
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto embedding = vtkSmartPointer<vtkDoubleArray>::New();
  embedding->SetName("embedding");
  embedding->SetNumberOfComponents(4);
  auto length = vtkSmartPointer<vtkDoubleArray>::New();
  length->SetName("length");
  auto line = vtkSmartPointer<vtkPolyLine>::New();
  line->GetPointIds()->SetNumberOfIds(static_cast<vtkIdType>(n));
  for (size_t k = 0; k < n; ++k) {
    points->InsertNextPoint(path.chart[k].data());
    embedding->InsertNextTuple(path.embedding[k].data());
    length->InsertNextValue(path.length[k]);
    line->GetPointIds()->SetId(static_cast<vtkIdType>(k), static_cast<vtkIdType>(k));
  }
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  lines->InsertNextCell(line);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->GetPointData()->AddArray(embedding);
  poly->GetPointData()->AddArray(length);

  AtomicOutput output(file);
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(writer);
  writer->SetFileName(output.temp_path().c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAscii();  // small files; readable in a text editor
  if (writer->Write() != 1 || !errors->messages.empty())
    throw Error(file + ": cannot write the path: " + errors->messages);
  output.commit();
}

}  // namespace spacemesh
