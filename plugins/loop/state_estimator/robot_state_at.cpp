#include "robot_state_at.h"

#include "filters/planar_motion_model.h"

#include <cmath>

namespace pushflow::estimator {

msg::RobotState robot_state_at(const msg::RobotState& robot, int64_t sample_stamp_ns, int64_t stamp_ns,
                               double max_extrapolation_s) {
  const double ahead_s = 1e-9 * static_cast<double>(stamp_ns - sample_stamp_ns);
  if (ahead_s <= 0.0 || ahead_s > max_extrapolation_s) return robot;
  const Eigen::Vector3d pose = filters::integrate_body_twist(Eigen::Vector3d(robot.x(), robot.y(), robot.theta()),
                                                             robot.v(), 0.0, robot.w(), ahead_s);
  msg::RobotState out = robot;
  out.set_x(pose(0));
  out.set_y(pose(1));
  out.set_theta(pose(2));
  out.mutable_header()->set_stamp_ns(stamp_ns);
  return out;
}

bool is_finite(const msg::RobotState& robot) {
  return std::isfinite(robot.x()) && std::isfinite(robot.y()) && std::isfinite(robot.theta()) &&
         std::isfinite(robot.v()) && std::isfinite(robot.w());
}

}  // namespace pushflow::estimator
