#include "sim_world_messages.h"

namespace pushflow::sim_world {

msg::Pose to_pose_msg(const Eigen::Isometry3d& T, const std::string& parent, const std::string& child,
                      int64_t stamp_ns) {
  msg::Pose m;
  m.mutable_header()->set_stamp_ns(stamp_ns);
  m.mutable_header()->set_frame_id(parent);
  m.set_child_frame_id(child);
  m.mutable_position()->set_x(T.translation().x());
  m.mutable_position()->set_y(T.translation().y());
  m.mutable_position()->set_z(T.translation().z());
  const Eigen::Quaterniond q(T.linear());
  m.mutable_orientation()->set_w(q.w());
  m.mutable_orientation()->set_x(q.x());
  m.mutable_orientation()->set_y(q.y());
  m.mutable_orientation()->set_z(q.z());
  return m;
}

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

msg::CameraInfo to_camera_info_msg(const sim::CameraIntrinsics& k, const Eigen::Isometry3d& T_R_C, int64_t stamp_ns) {
  msg::CameraInfo m;
  m.mutable_header()->set_stamp_ns(stamp_ns);
  m.mutable_header()->set_frame_id("C");
  m.set_width(static_cast<uint32_t>(k.width_px));
  m.set_height(static_cast<uint32_t>(k.height_px));
  m.set_fx(k.fx);
  m.set_fy(k.fy);
  m.set_cx(k.cx);
  m.set_cy(k.cy);
  *m.mutable_t_r_c() = to_pose_msg(T_R_C, "R", "C", stamp_ns);
  return m;
}

}  // namespace pushflow::sim_world
