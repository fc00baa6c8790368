#include "pose_conversion.h"

#include <cmath>
#include <sstream>

namespace pushflow::pnp {

bool to_isometry(const msg::Pose& pose, Eigen::Isometry3d* T, std::string* error) {
  const Eigen::Vector3d p(pose.position().x(), pose.position().y(), pose.position().z());
  Eigen::Quaterniond q(pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
                       pose.orientation().z());
  const double norm = q.norm();
  if (!p.allFinite() || !std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) {
    std::ostringstream os;
    os << "pose " << pose.header().frame_id() << "->" << pose.child_frame_id()
       << " is not a rigid transform (position " << p.transpose() << ", quaternion norm " << norm << ")";
    *error = os.str();
    return false;
  }
  q.normalize();
  T->setIdentity();
  T->linear() = q.toRotationMatrix();
  T->translation() = p;
  return true;
}

msg::Pose to_pose_msg(const Eigen::Isometry3d& T, int64_t stamp_ns, const std::string& frame_id,
                      const std::string& child_frame_id) {
  msg::Pose pose;
  pose.mutable_header()->set_stamp_ns(stamp_ns);
  pose.mutable_header()->set_frame_id(frame_id);
  pose.set_child_frame_id(child_frame_id);
  const Eigen::Vector3d p = T.translation();
  pose.mutable_position()->set_x(p.x());
  pose.mutable_position()->set_y(p.y());
  pose.mutable_position()->set_z(p.z());
  Eigen::Quaterniond q(Eigen::Matrix3d(T.linear()));
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign for the same rotation, easier to read and compare
  pose.mutable_orientation()->set_w(q.w());
  pose.mutable_orientation()->set_x(q.x());
  pose.mutable_orientation()->set_y(q.y());
  pose.mutable_orientation()->set_z(q.z());
  return pose;
}

}  // namespace pushflow::pnp
