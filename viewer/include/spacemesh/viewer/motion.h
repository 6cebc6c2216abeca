// The viewer's motion model (dissertation §4.7): a velocity in the camera's frame (forward,
// right, up) that held keys accelerate and damping slows, so that the camera glides to a stop
// instead of jumping. Stepped with a fixed time step by the scripted player and with the frame
// time by the window, it gives the distances that navigation's move() then carries along
// geodesics. No GL, no mesh.
#pragma once

#include <array>

namespace spacemesh::viewer {

// What the keys ask for on each axis, -1..1: forward (W/S), strafe right (D/A), up (E/Q).
struct MotionInput {
  double forward = 0, strafe = 0, vertical = 0;
};

struct MotionParams {
  // Terminal speed (R^4 length per second) with a key held: what the user sets.
  double max_speed = 1;
  // 1/s: a released key's velocity decays as exp(-damping t), coasting max_speed / damping.
  double damping = 6;
  // Below this fraction of max_speed with no key held the camera counts as stopped (velocity 0),
  // so that the viewer refines a still view instead of chasing a velocity that never reaches 0.
  double stop_fraction = 1e-3;
};

class MotionModel {
 public:
  explicit MotionModel(const MotionParams& params = {});
  // Advances by dt seconds under v' = a h - damping v per axis (h the held input, acceleration
  // a = max_speed * damping, so that the terminal speed is max_speed), integrated exactly, and
  // returns the displacement of this step per axis (forward, strafe, vertical).
  std::array<double, 3> step(const MotionInput& input, double dt);
  const std::array<double, 3>& velocity() const { return velocity_; }
  bool moving() const;
  void stop() { velocity_ = {0, 0, 0}; }  // at a boundary, or when the mesh is swapped
  void stop_axis(int axis) { velocity_[axis] = 0; }
  const MotionParams& params() const { return params_; }
  void set_max_speed(double speed) { params_.max_speed = speed; }

 private:
  MotionParams params_;
  std::array<double, 3> velocity_{};
};

}  // namespace spacemesh::viewer
