#include "spacemesh/viewer/script.h"

#include <cmath>
#include <sstream>

#include "spacemesh/util/error.h"

namespace spacemesh::viewer {

namespace {

bool is_key(const std::string& key) {
  static const char* const keys[] = {"w", "a", "s", "d", "q", "e", "left", "right", "up", "down"};
  for (const char* k : keys)
    if (key == k) return true;
  return false;
}

double number(const std::string& word, const std::string& where, const std::string& what) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != word.size() || !std::isfinite(value))
    throw Error(where + ": " + what + " must be a finite number, got '" + word + "'");
  return value;
}

}  // namespace

std::vector<ScriptCommand> parse_script(const std::string& text, const std::string& source,
                                        double dt) {
  std::vector<ScriptCommand> commands;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty()) continue;
    const std::string where = source + ":" + std::to_string(line_number);
    ScriptCommand c;
    c.line = line_number;
    auto arity = [&](size_t n, const char* usage) {
      if (w.size() != n + 1)
        throw Error(where + ": '" + w[0] + "' takes " + usage + " (got " +
                    std::to_string(w.size() - 1) + " words)");
    };
    auto ticks = [&](double seconds) {
      if (seconds < 0) throw Error(where + ": seconds must be >= 0, got " + w.back());
      return static_cast<int>(std::lround(seconds / dt));
    };
    const std::string& op = w[0];
    if (op == "key") {
      arity(2, "KEY SECONDS");
      if (!is_key(w[1]))
        throw Error(where + ": unknown key '" + w[1] +
                    "' (expected w a s d q e left right up down)");
      c.op = ScriptOp::kKey;
      c.name = w[1];
      c.number = number(w[2], where, "seconds");
      c.ticks = ticks(c.number);
    } else if (op == "turn") {
      arity(2, "yaw|pitch|roll DEGREES");
      if (w[1] != "yaw" && w[1] != "pitch" && w[1] != "roll")
        throw Error(where + ": unknown turn '" + w[1] + "' (expected yaw, pitch or roll)");
      c.op = ScriptOp::kTurn;
      c.name = w[1];
      c.number = number(w[2], where, "degrees");
    } else if (op == "mouse") {
      arity(2, "DX DY");
      c.op = ScriptOp::kMouse;
      c.dx = number(w[1], where, "DX");
      c.dy = number(w[2], where, "DY");
    } else if (op == "set") {
      arity(2, "NAME VALUE");
      static const char* const names[] = {"fov",       "shade",  "scale", "samples",
                                          "geodesics", "device", "speed"};
      bool known = false;
      for (const char* n : names) known = known || w[1] == n;
      if (!known)
        throw Error(where + ": unknown setting '" + w[1] +
                    "' (expected fov, shade, scale, samples, geodesics, device or speed)");
      c.op = ScriptOp::kSet;
      c.name = w[1];
      c.value = w[2];
    } else if (op == "set-param") {
      arity(2, "NAME VALUE");
      c.op = ScriptOp::kSetParam;
      c.name = w[1];
      c.value = w[2];
      c.number = number(w[2], where, "the value of " + w[1]);
    } else if (op == "wait") {
      arity(1, "SECONDS");
      c.op = ScriptOp::kWait;
      c.number = number(w[1], where, "seconds");
      c.ticks = ticks(c.number);
    } else if (op == "wait-refined") {
      arity(0, "nothing");
      c.op = ScriptOp::kWaitRefined;
    } else if (op == "screenshot" || op == "screenshot-window") {
      arity(1, "FILE.png");
      c.op = op == "screenshot" ? ScriptOp::kScreenshot : ScriptOp::kScreenshotWindow;
      c.name = w[1];
    } else if (op == "record") {
      arity(1, "FILE | stop");
      c.op = ScriptOp::kRecord;
      c.name = w[1];
    } else if (op == "quit") {
      arity(0, "nothing");
      c.op = ScriptOp::kQuit;
    } else {
      throw Error(where + ": unknown command '" + op +
                  "' (expected key, turn, mouse, set, set-param, wait, wait-refined, screenshot, "
                  "screenshot-window, record or quit)");
    }
    commands.push_back(c);
  }
  return commands;
}

MotionInput key_motion(const std::string& key) {
  MotionInput m;
  if (key == "w") m.forward = 1;
  if (key == "s") m.forward = -1;
  if (key == "d") m.strafe = 1;
  if (key == "a") m.strafe = -1;
  if (key == "e") m.vertical = 1;
  if (key == "q") m.vertical = -1;
  return m;
}

void key_turn(const std::string& key, double dt, double& yaw, double& pitch) {
  const double d = kArrowTurnDegreesPerSecond * dt;
  if (key == "left") yaw -= d;
  if (key == "right") yaw += d;
  if (key == "up") pitch += d;
  if (key == "down") pitch -= d;
}

ScriptPlayer::ScriptPlayer(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}

const ScriptCommand* ScriptPlayer::current() const {
  return next_ < commands_.size() ? &commands_[next_] : nullptr;
}

ScriptPlayer::Tick ScriptPlayer::tick(double dt, bool settled) {
  Tick tick;
  while (next_ < commands_.size()) {
    const ScriptCommand& c = commands_[next_];
    if (c.op == ScriptOp::kQuit) {
      next_ = commands_.size();
      break;
    }
    if (c.op == ScriptOp::kKey || c.op == ScriptOp::kWait) {
      if (ticks_left_ < 0) ticks_left_ = c.ticks;
      if (ticks_left_ == 0) {
        ticks_left_ = -1;
        ++next_;
        continue;
      }
      if (c.op == ScriptOp::kKey) {
        tick.motion = key_motion(c.name);
        key_turn(c.name, dt, tick.yaw, tick.pitch);
      }
      if (--ticks_left_ == 0) {
        ticks_left_ = -1;
        ++next_;
      }
      break;  // this step is spent
    }
    if (c.op == ScriptOp::kWaitRefined) {
      // Actions collected in this step have not been applied yet, so `settled` predates them.
      if (!settled || !tick.actions.empty()) break;
      ++next_;
      continue;
    }
    // Instant commands run before this step. One that changes the view (a turn, a setting)
    // makes the view unsettled, so stop here and let the viewer apply it before a wait-refined.
    tick.actions.push_back(c);
    ++next_;
  }
  tick.finished = next_ >= commands_.size() && tick.actions.empty() && tick.motion.forward == 0 &&
                  tick.motion.strafe == 0 && tick.motion.vertical == 0 && tick.yaw == 0 &&
                  tick.pitch == 0;
  return tick;
}

}  // namespace spacemesh::viewer
