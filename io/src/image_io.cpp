#include "spacemesh/io/image_io.h"

#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkJPEGReader.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <filesystem>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"
#include "vtk_errors.h"

namespace spacemesh {

void write_png(const RgbImage& image, const std::string& path) {
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != 3 * static_cast<size_t>(image.width) * image.height)
    throw Error(path + ": image of " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " has " + std::to_string(image.pixels.size()) +
                " bytes, not 3 per pixel");
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
  // VTK images start at the bottom row; ours start at the top.
  for (int y = 0; y < image.height; ++y)
    std::copy(image.at(0, y), image.at(0, y) + 3 * image.width,
              out + 3 * static_cast<size_t>(image.height - 1 - y) * image.width);
  AtomicOutput output(path);
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(writer);
  writer->SetFileName(output.temp_path().c_str());
  writer->SetInputData(data);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !errors->messages.empty())
    throw Error(path + ": cannot write PNG: " +
                (errors->messages.empty()
                     ? std::string("VTK error code ") + std::to_string(writer->GetErrorCode())
                     : errors->messages));
  output.commit();
}

RgbImage read_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such image file");
  vtkSmartPointer<vtkImageReader2> reader;
  auto png = vtkSmartPointer<vtkPNGReader>::New();
  auto jpeg = vtkSmartPointer<vtkJPEGReader>::New();
  if (png->CanReadFile(path.c_str()))
    reader = png;
  else if (jpeg->CanReadFile(path.c_str()))
    reader = jpeg;
  else
    throw Error(path + ": not a PNG or JPEG image");
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3] = {0, 0, 0};
  data->GetDimensions(dims);
  vtkDataArray* scalars = data->GetPointData()->GetScalars();
  if (!errors->messages.empty() || !scalars || dims[0] < 1 || dims[1] < 1)
    throw Error(path + ": cannot read image" +
                (errors->messages.empty() ? std::string() : ": " + errors->messages));
  const int components = scalars->GetNumberOfComponents();
  RgbImage image;
  image.width = dims[0];
  image.height = dims[1];
  image.pixels.resize(3 * static_cast<size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const vtkIdType id = static_cast<vtkIdType>(image.height - 1 - y) * image.width + x;
      uint8_t* px = image.at(x, y);
      for (int c = 0; c < 3; ++c) {
        // Grey (+alpha) images repeat their first component; alpha is dropped.
        const int source = components >= 3 ? c : 0;
        px[c] = static_cast<uint8_t>(scalars->GetComponent(id, source));
      }
    }
  return image;
}

}  // namespace spacemesh
