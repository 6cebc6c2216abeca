// spaceview's command line: the options as text, and what they turn into (the space, the view
// settings, the start camera, the script), naming the flag of any bad value. The window itself
// (GLFW, ImGui) lives in apps/spaceview_main.cpp; the viewer's logic in viewer/.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "spacemesh/viewer/script.h"
#include "spacemesh/viewer/viewer.h"

namespace CLI {
class App;
}

namespace spacemesh::app {

struct SpaceviewCommand {
  std::string mesh;   // .vtu, .bases or a spec .toml; may come from --scene's [space]
  std::string scene;  // --scene: a scene file (docs/scenes.md): space, camera, sky, objects
  std::string eye, look, up = "0,0,1";
  double fov_degrees = 0;  // 0: the space's default view, else 60
  std::string size = "640x360";
  std::string shade = "checker";
  std::string device = "auto";
  std::string precision;
  std::string geodesics, launch;
  double speed = 0;  // 0: an eighth of the space's R^4 size per second
  double scale = 1, preview_scale = 0.25;
  int samples = 1;  // rays per pixel of the refined view (the preview takes one)
  int max_steps = 100000;
  double max_length = 0;  // every ray ends at this geodesic length; 0: none
  std::string script;
  double script_timeout = 120;  // seconds a wait-refined may take
  bool benchmark = false;
  int benchmark_frames = 10;
  std::string benchmark_scales = "0.25,0.5,1";
  bool no_check = false;
  std::set<std::string> given;  // the options given on the command line ("--eye", "MESH", ...)
};

void add_spaceview_options(CLI::App& app, SpaceviewCommand& command);

// The fixed time step of scripts, seconds.
inline constexpr double kScriptTimeStep = 1.0 / 30;

struct SpaceviewSetup {
  std::shared_ptr<const viewer::Space> space;
  viewer::ViewSettings settings;
  ChartView start;
  viewer::MotionParams motion;
  std::vector<viewer::ScriptCommand> script;  // empty without --script
};
// Checks the options, reads the script, then loads (or generates) the mesh. Throws Error.
SpaceviewSetup prepare_spaceview(const SpaceviewCommand& command, std::ostream& log);

// Renders --benchmark-frames frames per scale of --benchmark-scales from the start camera on the
// calling thread (what the render worker does per frame) and prints one JSON object.
int run_spaceview_benchmark(const SpaceviewCommand& command, const SpaceviewSetup& setup,
                            std::ostream& out, std::ostream& log);

// The message for a missing display, naming the offscreen option.
std::string no_display_message(const std::string& detail);

}  // namespace spacemesh::app
