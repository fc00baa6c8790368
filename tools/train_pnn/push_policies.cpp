#include "push_policies.h"

#include <algorithm>
#include <cmath>

namespace pushflow::train_pnn {

PushPolicy::PushPolicy(PolicyKind kind, const Eigen::Vector2d& goal_xy_m, uint64_t seed)
    : kind_(kind), goal_(goal_xy_m), rng_(seed) {
  std::uniform_real_distribution<double> cruise(0.15, 0.8), gain(0.5, 3.0);
  v_mean_ = cruise(rng_);
  centring_gain_ = gain(rng_);
}

Eigen::Vector2d PushPolicy::command(const PlanarPose& robot, const PlanarPose& box, double dt_s) {
  // Box centre in the robot frame: where it sits on the bumper.
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const double dx = box.x - robot.x, dy = box.y - robot.y;
  const double box_x_R = c * dx + s * dy, box_y_R = -s * dx + c * dy;
  const double bearing = std::atan2(box_y_R, std::max(box_x_R, 0.05));

  // Noise with a correlation time of about a second, so commands vary smoothly like a controller's.
  const double keep = std::exp(-dt_s / 1.0), kick = std::sqrt(1.0 - keep * keep);
  v_noise_ = keep * v_noise_ + kick * 0.25 * normal_(rng_);
  w_noise_ = keep * w_noise_ + kick * 0.6 * normal_(rng_);

  double v = 0, w = 0;
  if (kind_ == PolicyKind::kExploratory) {
    v = v_mean_ + v_noise_;
    w = w_noise_ + centring_gain_ * bearing;
  } else {
    // Turn so that the box heads for the goal, while keeping it centred on the bumper.
    const double to_goal = std::atan2(goal_.y() - box.y, goal_.x() - box.x);
    const double heading_error = wrap_angle(to_goal - robot.theta);
    v = std::min(v_mean_ + 0.2, 0.8) + 0.3 * v_noise_;
    w = 1.2 * heading_error + 1.5 * bearing + 0.3 * w_noise_;
  }
  return {std::clamp(v, -0.2, 0.9), std::clamp(w, -1.2, 1.2)};
}

}  // namespace pushflow::train_pnn
