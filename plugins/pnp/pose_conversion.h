#pragma once
// msg::Pose <-> Eigen::Isometry3d. The message stores T_parent_child as a position and a unit quaternion.

#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

namespace pushflow::pnp {

// False (with *error) when the pose has a non-finite value or a quaternion too far from unit length to be a
// rotation; a slightly off-unit quaternion is normalized.
bool to_isometry(const msg::Pose& pose, Eigen::Isometry3d* T, std::string* error);

msg::Pose to_pose_msg(const Eigen::Isometry3d& T, int64_t stamp_ns, const std::string& frame_id,
                      const std::string& child_frame_id);

}  // namespace pushflow::pnp
