#include "surface_codes/message_geometry.h"

#include <cmath>

namespace surface_codes {

using pushflow::Status;

Status pose_from_msg(const pushflow::msg::Pose& pose, const std::string& what, Eigen::Isometry3d* T) {
  const auto& p = pose.position();
  const auto& q = pose.orientation();
  PF_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))
      << what << " pose has a non-finite position";
  const double norm = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).norm();
  PF_CHECK(std::isfinite(norm) && norm > 1e-9) << what << " pose has no orientation (quaternion norm " << norm << ")";
  *T = pushflow::pose_from_msg(pose);
  return Status::Ok();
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
