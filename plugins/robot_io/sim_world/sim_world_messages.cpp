#include "sim_world_messages.h"

namespace pushflow::sim_world {

msg::RobotState to_robot_state_msg(const sim::RobotPlanarState& s, int64_t stamp_ns) {
  msg::RobotState m;
  m.mutable_header()->set_stamp_ns(stamp_ns);
  m.mutable_header()->set_frame_id("W");
  m.set_x(s.x);
  m.set_y(s.y);
  m.set_theta(s.theta);
  m.set_v(s.v);
  m.set_w(s.w);
  return m;
}

msg::ObjectState to_object_state_msg(const sim::ObjectPlanarState& s, int64_t stamp_ns) {
  msg::ObjectState m;
  m.mutable_header()->set_stamp_ns(stamp_ns);
  m.mutable_header()->set_frame_id("W");
  m.set_x(s.x);
  m.set_y(s.y);
  m.set_theta(s.theta);
  m.set_vx(s.vx);
  m.set_vy(s.vy);
  m.set_omega(s.omega);
  return m;
}

msg::CameraInfo to_camera_info_msg(const camera::PinholeCamera& k, const Eigen::Isometry3d& T_R_C, int64_t stamp_ns) {
  return camera_info_to_msg(k.width, k.height, k.fx, k.fy, k.cx, k.cy, T_R_C, stamp_ns);
}

}  // namespace pushflow::sim_world
