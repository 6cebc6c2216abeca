#include "spacemesh/viewer/motion.h"

#include <cmath>

namespace spacemesh::viewer {

MotionModel::MotionModel(const MotionParams& params) : params_(params) {}

std::array<double, 3> MotionModel::step(const MotionInput& input, double dt) {
  // v' = a h - k v integrated exactly over the step (not Euler), so that the terminal speed is
  // max_speed and a flight does not depend on the frame rate: the window's variable frame time
  // and a script's fixed step move the camera alike.
  const double held[3] = {input.forward, input.strafe, input.vertical};
  const double k = params_.damping;
  const double decay = std::exp(-k * dt);
  bool any_held = false;
  std::array<double, 3> displacement{};
  for (int axis = 0; axis < 3; ++axis) {
    const double h = std::fmax(-1.0, std::fmin(1.0, held[axis]));
    if (h != 0) any_held = true;
    const double terminal = params_.max_speed * h;  // a h / k
    const double v0 = velocity_[axis];
    velocity_[axis] = terminal + (v0 - terminal) * decay;
    displacement[axis] = terminal * dt + (v0 - terminal) * (1 - decay) / k;
  }
  if (!any_held) {
    const double speed = std::sqrt(velocity_[0] * velocity_[0] + velocity_[1] * velocity_[1] +
                                   velocity_[2] * velocity_[2]);
    if (speed < params_.stop_fraction * params_.max_speed) stop();
  }
  return displacement;
}

bool MotionModel::moving() const {
  return velocity_[0] != 0 || velocity_[1] != 0 || velocity_[2] != 0;
}

}  // namespace spacemesh::viewer
