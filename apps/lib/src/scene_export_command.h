// spacetrace scene-export: a scene's objects as triangulated surfaces (.vtp) in the space-mesh's
// chart coordinates, to open beside the mesh's .vtu in ParaView. Private to the app library.
#pragma once

#include <ostream>
#include <string>

namespace CLI {
class App;
}

namespace spacemesh::app {

struct SceneExportCommand {
  std::string scene;   // SCENE.toml
  std::string mesh;    // --mesh: overrides the scene's [space]
  std::string output;  // -o objects.vtp
  bool no_check = false;
};

CLI::App* add_scene_export_subcommand(CLI::App& app, SceneExportCommand& command);
void run_scene_export(const SceneExportCommand& command, std::ostream& log);

}  // namespace spacemesh::app
