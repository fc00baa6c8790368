#include "pose_conversion.h"

#include <cmath>
#include <sstream>

namespace pushflow::pnp {

bool to_isometry(const msg::Pose& pose, Eigen::Isometry3d* T, std::string* error) {
  const Eigen::Vector3d p(pose.position().x(), pose.position().y(), pose.position().z());
  const auto& q = pose.orientation();
  const double norm = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).norm();
  if (!p.allFinite() || !std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) {
    std::ostringstream os;
    os << "pose " << pose.header().frame_id() << "->" << pose.child_frame_id()
       << " is not a rigid transform (position " << p.transpose() << ", quaternion norm " << norm << ")";
    *error = os.str();
    return false;
  }
  *T = pose_from_msg(pose);
  return true;
}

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
