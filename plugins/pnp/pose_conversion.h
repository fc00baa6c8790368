#pragma once
// msg::Pose <-> Eigen::Isometry3d for the PnP node: the SDK's conversions (pushflow/pose_conversions.h) with the
// checks and the quaternion sign the node's inputs and outputs need.

#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

namespace pushflow::pnp {

// False (with *error) when the pose has a non-finite value or a quaternion too far from unit length to be a
// rotation; a slightly off-unit quaternion is normalized.
bool to_isometry(const msg::Pose& pose, Eigen::Isometry3d* T, std::string* error);

// pose_to_msg with the quaternion's sign chosen so that w >= 0.
msg::Pose to_pose_msg(const Eigen::Isometry3d& T, int64_t stamp_ns, const std::string& frame_id,
                      const std::string& child_frame_id);

}  // namespace pushflow::pnp
