// Scripted input for the viewer (`spaceview --script FILE`): one command a line, played with a
// fixed time step so that a script moves the camera the same way on every machine, however fast
// the frames render. docs/spaceview.md lists the commands.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/viewer/motion.h"

namespace spacemesh::viewer {

enum class ScriptOp {
  kKey,               // key K SECONDS: hold a key (w a s d q e, left right up down) for SECONDS
  kTurn,              // turn yaw|pitch|roll DEGREES
  kMouse,             // mouse DX DY: a mouse drag of DX, DY pixels
  kSet,               // set NAME VALUE: fov, shade, scale, samples, geodesics, device, speed
  kSetParam,          // set-param NAME VALUE: a space parameter (re-meshes)
  kWait,              // wait SECONDS
  kWaitRefined,       // wait-refined: until the current view is shown at full resolution
  kScreenshot,        // screenshot FILE.png: the traced view, at its full resolution
  kScreenshotWindow,  // screenshot-window FILE.png: the whole window, panel included
  kRecord,  // record FILE: start recording the camera path into FILE; record stop: write it
  kQuit,
};

struct ScriptCommand {
  ScriptOp op = ScriptOp::kQuit;
  int line = 0;       // 1-based line in the script
  std::string name;   // key, turn axis, setting or parameter name, file
  std::string value;  // set / set-param value
  double number = 0;  // seconds, degrees
  double dx = 0, dy = 0;
  int ticks = 0;  // kKey, kWait: time steps (seconds / dt, rounded)
};

// Parses a script; blank lines and '#' comments are skipped. Throws Error "SOURCE:LINE: ..."
// naming the command and the bad word.
std::vector<ScriptCommand> parse_script(const std::string& text, const std::string& source,
                                        double dt);

// The axes a held key drives (zero for the arrow keys, which turn).
MotionInput key_motion(const std::string& key);
// Degrees per second the arrow keys turn by (yaw, pitch).
inline constexpr double kArrowTurnDegreesPerSecond = 90;
void key_turn(const std::string& key, double dt, double& yaw, double& pitch);

// Plays a script one time step at a time.
class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptCommand> commands);
  struct Tick {
    MotionInput motion;                  // keys held during this step
    double yaw = 0, pitch = 0;           // arrow-key turns during this step, degrees
    std::vector<ScriptCommand> actions;  // instant commands to run before this step
    bool finished = false;               // quit, or the end of the script
  };
  // One step of dt seconds. `settled`: the view is refined and nothing is pending (the camera
  // is still, no re-mesh runs), which wait-refined waits for.
  Tick tick(double dt, bool settled);
  bool finished() const { return next_ >= commands_.size(); }
  // The command being played (for error messages), or nullptr when finished.
  const ScriptCommand* current() const;

 private:
  std::vector<ScriptCommand> commands_;
  size_t next_ = 0;
  int ticks_left_ = -1;  // of the current key / wait command; -1 before it starts
};

}  // namespace spacemesh::viewer
