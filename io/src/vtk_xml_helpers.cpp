#include "vtk_xml_helpers.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkStringArray.h>

#include <algorithm>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"
#include "vtk_errors.h"

namespace spacemesh {

vtkSmartPointer<vtkUnsignedCharArray> text_array(const char* name, const std::string& text) {
  auto a = make<vtkUnsignedCharArray>();
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(text.size()));
  for (size_t i = 0; i < text.size(); ++i)
    a->SetValue(static_cast<vtkIdType>(i), static_cast<unsigned char>(text[i]));
  return a;
}

std::string field_text(vtkFieldData* fd, const char* name) {
  if (!fd) return "";
  vtkAbstractArray* a = fd->GetAbstractArray(name);
  if (auto* s = vtkStringArray::SafeDownCast(a))
    return s->GetNumberOfValues() ? s->GetValue(0) : "";
  auto* bytes = vtkUnsignedCharArray::SafeDownCast(a);
  if (!bytes) return "";
  std::string text(static_cast<size_t>(bytes->GetNumberOfValues()), '\0');
  for (vtkIdType i = 0; i < bytes->GetNumberOfValues(); ++i)
    text[static_cast<size_t>(i)] = static_cast<char>(bytes->GetValue(i));
  return text;
}

void write_atomically_with(vtkXMLWriter* writer, const std::string& path,
                           const WriteProgress& progress) {
  AtomicOutput out(path);
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(writer);
  // VTK reports its progress (ProgressEvent, 0..1) once per pass over the data, so it can start
  // again from 0; what is told is the furthest it has got.
  struct Told {
    const WriteProgress* tell;
    double furthest = 0;
  } told{&progress};
  auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
  observer->SetClientData(&told);
  observer->SetCallback([](vtkObject* caller, unsigned long, void* client, void*) {
    auto& t = *static_cast<Told*>(client);
    t.furthest = std::max(t.furthest, static_cast<vtkAlgorithm*>(caller)->GetProgress());
    (*t.tell)("writing", t.furthest);
  });
  if (progress) {
    progress("writing", 0);
    writer->AddObserver(vtkCommand::ProgressEvent, observer);
  }
  writer->SetFileName(out.temp_path().c_str());
  if (writer->Write() != 1 || !errors->messages.empty())
    throw Error(path + ": VTK could not write the file: " + errors->messages);
  out.commit();
}

}  // namespace spacemesh
