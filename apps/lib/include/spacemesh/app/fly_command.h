// `spacetrace fly` (one camera move, printed) and `spacetrace animate` (the frames of a straight
// geodesic flight), on the tracer's navigation (spacemesh/tracer/navigation.h). CLI11 stays
// private: the subcommands are declared here on an app the caller owns.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace spacemesh::app {

inline constexpr int kDefaultFlightSteps = 1000000;

// A chart camera and how it moves: turns first (yaw, pitch, roll, degrees), then forward, strafe
// and vertical flights (R^4 lengths, negative backward / left / down), each from where the last
// ended; a flight that stops at a boundary ends the sequence there.
struct FlyCommand {
  std::string mesh;
  std::string eye, look, up = "0,0,1";
  double forward = 0, strafe = 0, vertical = 0;
  double yaw = 0, pitch = 0, roll = 0;
  std::string geodesics, launch;  // empty: smooth where the mesh can, as render
  int max_steps = kDefaultFlightSteps;
  bool json = false;
  bool no_check = false;  // trace a mesh that spacemesh's checks reject
};

// A straight flight along look: `fps * duration` frames, frame k from the camera that
// `fly --forward k * speed / fps` gives, written as OUTPUT/frame_%04d.png.
struct AnimateCommand {
  std::string mesh;
  std::string eye, look, up = "0,0,1";
  double speed = 1, duration = 2, fps = 24;
  std::optional<double> fov_degrees;  // default 60; a camera path gives its own
  std::string size = "640x360";
  std::string output;  // a directory
  std::string path;    // a camera path file (keyframes or a flight) instead of --eye/--look
  std::string scene;   // a scene file (docs/scenes.md): its objects, and its space without MESH
  std::string video;   // an .mp4 made from the frames by ffmpeg
  std::string shade = "checker";
  std::string camera = "pinhole";  // as in RenderCommand
  int samples = 1;
  std::string sky_rotate;
  std::string device = "auto";
  std::string precision;
  std::string geodesics, launch;
  int max_steps = 100000;  // per ray
  double max_length = 0;   // every ray ends at this geodesic length; 0: none
  bool no_check = false;
};

CLI::App* add_fly_subcommand(CLI::App& app, FlyCommand& command);
CLI::App* add_animate_subcommand(CLI::App& app, AnimateCommand& command);

// Prints the moved camera (JSON with --json). Returns 0 when the moves ended "ok" or "boundary",
// 1 when a flight hit the step cap or was lost to rounding (the camera is still printed).
int run_fly(const FlyCommand& command, std::ostream& out, std::ostream& log);
// Renders the frames that are not there yet (each written atomically, so a rerun resumes after
// the last complete frame); refuses a directory holding frames of another flight.
int run_animate(const AnimateCommand& command, std::ostream& log);

}  // namespace spacemesh::app
