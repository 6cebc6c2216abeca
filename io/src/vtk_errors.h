// Internal: collects VTK error messages instead of letting VTK print them, so that a failed read
// or write becomes one spacemesh::Error naming the file.
#pragma once

#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <string>

namespace spacemesh {

class VtkErrorCollector : public vtkCommand {
 public:
  static VtkErrorCollector* New() { return new VtkErrorCollector; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    if (event == vtkCommand::ErrorEvent || event == vtkCommand::WarningEvent) {
      if (!messages.empty()) messages += "; ";
      std::string text = data ? static_cast<const char*>(data) : "unknown VTK error";
      while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
      messages += text;
    }
  }
  void watch(vtkObject* object) {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }
  std::string messages;
};

}  // namespace spacemesh
