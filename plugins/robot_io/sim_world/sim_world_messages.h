#pragma once
// Conversions from the simulated world's states to the port messages (poses: pose_to_msg of the SDK).

#include <pushflow/pushflow.h>
#include <sim/push_world.h>

#include <Eigen/Geometry>

namespace pushflow::sim_world {

msg::RobotState to_robot_state_msg(const sim::RobotPlanarState& s, int64_t stamp_ns);
msg::ObjectState to_object_state_msg(const sim::ObjectPlanarState& s, int64_t stamp_ns);
msg::CameraInfo to_camera_info_msg(const camera::PinholeCamera& k, const Eigen::Isometry3d& T_R_C, int64_t stamp_ns);

}  // namespace pushflow::sim_world
