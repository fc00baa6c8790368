#include "pose_conversion.h"

namespace pushflow::pnp {

msg::Pose to_pose_msg(const Eigen::Isometry3d& T, int64_t stamp_ns, const std::string& frame_id,
                      const std::string& child_frame_id) {
  msg::Pose pose = pose_to_msg(T, stamp_ns, frame_id, child_frame_id);
  const auto& q = pose.orientation();
  if (q.w() < 0.0) {  // one sign for the same rotation, easier to read and compare
    *pose.mutable_orientation() = quaternion_to_msg(Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()));
  }
  return pose;
}

}  // namespace pushflow::pnp
