// Internal: collects VTK error messages instead of letting VTK print them, so that a failed read
// or write becomes one spacemesh::Error naming the file.
#pragma once

#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <regex>
#include <string>

namespace spacemesh {

// VTK opens each message with its source file and line and the object's class and address
// ("ERROR: In ./IO/XML/vtkXMLDataReader.cxx, line 444\nvtkXMLUnstructuredGridReader
// (0x5654...): Cannot read ..."); only the rest means anything to a user, on one line.
inline std::string vtk_message_text(std::string text) {
  for (const char* origin : {"ERROR: In ", "Warning: In ", "Generic Warning: In "})
    if (text.rfind(origin, 0) == 0) {
      const size_t newline = text.find('\n');
      text = newline == std::string::npos ? std::string() : text.substr(newline + 1);
      break;
    }
  static const std::regex kObject(R"(^\s*vtk[A-Za-z0-9_]+ \(0x[0-9a-fA-F]+\): )");
  text = std::regex_replace(text, kObject, "", std::regex_constants::format_first_only);
  std::string line;
  for (char c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == ' ' && (line.empty() || line.back() == ' ')) continue;
    line += c;
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

class VtkErrorCollector : public vtkCommand {
 public:
  static VtkErrorCollector* New() { return new VtkErrorCollector; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    if (event == vtkCommand::ErrorEvent || event == vtkCommand::WarningEvent) {
      std::string text =
          vtk_message_text(data ? static_cast<const char*>(data) : "unknown VTK error");
      if (text.empty()) text = "unknown VTK error";
      // VTK's readers often repeat the parser's complaint; one copy is enough.
      if (messages.find(text) != std::string::npos) return;
      if (!messages.empty()) messages += "; ";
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
