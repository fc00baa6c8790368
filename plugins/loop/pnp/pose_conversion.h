#pragma once
// Eigen::Isometry3d -> msg::Pose for the PnP node: the SDK's pose_to_msg with one quaternion sign. The node reads
// its input poses with the SDK's validating pose_from_msg(pose, what, &T) (pushflow/pose_conversions.h).

#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

namespace pushflow::pnp {

// pose_to_msg with the quaternion's sign chosen so that w >= 0.
msg::Pose to_pose_msg(const Eigen::Isometry3d& T, int64_t stamp_ns, const std::string& frame_id,
                      const std::string& child_frame_id);

}  // namespace pushflow::pnp
