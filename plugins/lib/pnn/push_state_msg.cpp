#include "pnn/push_state_msg.h"

#include <cmath>

namespace pushflow::pnn {

Status state_from_msg(const msg::PushState& msg, const StateLimits& limits, Eigen::Matrix<float, kStateDim, 1>* state) {
  const msg::RobotState& r = msg.robot();
  const msg::ObjectState& o = msg.object();
  const double values[kStateDim] = {r.x(), r.y(), r.theta(), r.v(), r.w(), o.x(), o.y(), o.theta(), o.vx(), o.vy(),
                                    o.omega()};
  static const char* const kNames[kStateDim] = {"robot.x", "robot.y", "robot.theta", "robot.v", "robot.w", "object.x",
                                                "object.y", "object.theta", "object.vx", "object.vy", "object.omega"};
  for (int i = 0; i < kStateDim; ++i) {
    PF_CHECK(std::isfinite(values[i])) << "state " << kNames[i] << " is not finite (" << values[i] << ")";
  }
  for (int i : {kRobotX, kRobotY, kObjectX, kObjectY}) {
    PF_CHECK(std::abs(values[i]) <= limits.max_abs_position_m)
        << "state " << kNames[i] << " = " << values[i] << " m is outside +-" << limits.max_abs_position_m << " m";
  }
  PF_CHECK(std::abs(r.v()) <= limits.max_robot_speed_mps)
      << "state robot.v = " << r.v() << " m/s exceeds " << limits.max_robot_speed_mps;
  PF_CHECK(std::abs(r.w()) <= limits.max_robot_yaw_rate_radps)
      << "state robot.w = " << r.w() << " rad/s exceeds " << limits.max_robot_yaw_rate_radps;
  PF_CHECK(std::hypot(o.vx(), o.vy()) <= limits.max_object_speed_mps)
      << "state object speed " << std::hypot(o.vx(), o.vy()) << " m/s exceeds " << limits.max_object_speed_mps;
  PF_CHECK(std::abs(o.omega()) <= limits.max_object_yaw_rate_radps)
      << "state object.omega = " << o.omega() << " rad/s exceeds " << limits.max_object_yaw_rate_radps;
  const double distance = std::hypot(o.x() - r.x(), o.y() - r.y());
  PF_CHECK(distance <= limits.max_robot_object_distance_m)
      << "state has the box " << distance << " m from the robot, more than " << limits.max_robot_object_distance_m;
  for (int i = 0; i < kStateDim; ++i) (*state)(i) = static_cast<float>(values[i]);
  return Status::Ok();
}

}  // namespace pushflow::pnn
