#include "surface_codes/message_geometry.h"

#include <cmath>

namespace surface_codes {

using pushflow::Status;

Status pose_from_msg(const pushflow::msg::Pose& pose, const std::string& what, Eigen::Isometry3d* T) {
  const auto& p = pose.position();
  const auto& q = pose.orientation();
  const Eigen::Quaterniond quaternion(q.w(), q.x(), q.y(), q.z());
  PF_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))
      << what << " pose has a non-finite position";
  const double norm = quaternion.norm();
  PF_CHECK(std::isfinite(norm) && norm > 1e-9) << what << " pose has no orientation (quaternion norm " << norm << ")";
  T->setIdentity();
  T->linear() = quaternion.normalized().toRotationMatrix();
  T->translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
  return Status::Ok();
}

pushflow::msg::Pose pose_to_msg(const Eigen::Isometry3d& T, int64_t stamp_ns, const std::string& frame_id,
                                const std::string& child_frame_id) {
  pushflow::msg::Pose pose;
  pose.mutable_header()->set_stamp_ns(stamp_ns);
  pose.mutable_header()->set_frame_id(frame_id);
  pose.set_child_frame_id(child_frame_id);
  pose.mutable_position()->set_x(T.translation().x());
  pose.mutable_position()->set_y(T.translation().y());
  pose.mutable_position()->set_z(T.translation().z());
  const Eigen::Quaterniond q(T.rotation());
  pose.mutable_orientation()->set_w(q.w());
  pose.mutable_orientation()->set_x(q.x());
  pose.mutable_orientation()->set_y(q.y());
  pose.mutable_orientation()->set_z(q.z());
  return pose;
}

Status camera_from_msg(const pushflow::msg::CameraInfo& info, PinholeCamera* camera) {
  PF_CHECK(std::isfinite(info.fx()) && std::isfinite(info.fy()) && info.fx() > 0 && info.fy() > 0)
      << "camera info has no focal length (fx " << info.fx() << ", fy " << info.fy() << ")";
  PF_CHECK(std::isfinite(info.cx()) && std::isfinite(info.cy())) << "camera info has a non-finite principal point";
  camera->fx = info.fx();
  camera->fy = info.fy();
  camera->cx = info.cx();
  camera->cy = info.cy();
  camera->width = static_cast<int>(info.width());
  camera->height = static_cast<int>(info.height());
  return Status::Ok();
}

}  // namespace surface_codes
