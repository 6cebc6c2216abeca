// Internal to io: what the VTK XML writers and readers of 3D and 2D space-meshes share. Text
// metadata in UInt8 arrays, and writing through a temporary file with VTK's errors collected.
#pragma once

#include <vtkFieldData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLWriter.h>

#include <functional>
#include <string>

namespace spacemesh {

template <typename T>
vtkSmartPointer<T> make() {
  return vtkSmartPointer<T>::New();
}

// Text metadata goes into UInt8 DataArrays (UTF-8 bytes) rather than vtkStringArray: VTK writes
// string arrays as <Array> elements that other readers of raw appended data (meshio) cannot
// locate, so such files would be unreadable outside VTK.
vtkSmartPointer<vtkUnsignedCharArray> text_array(const char* name, const std::string& text);

// The text of field array `name`: UInt8 bytes, or the first value of a string array (older
// files); "" when absent.
std::string field_text(vtkFieldData* fd, const char* name);

// Progress of a write: a stage name and the fraction done, 0..1.
using WriteProgress = std::function<void(const std::string& stage, double fraction)>;

// Writes with `writer` (its input and data mode already set) into a temporary file beside
// `path`, renamed over it only when VTK reports no error; otherwise an Error naming `path`.
void write_atomically_with(vtkXMLWriter* writer, const std::string& path,
                           const WriteProgress& progress = {});

}  // namespace spacemesh
