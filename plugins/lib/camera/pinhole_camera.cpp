#include "camera/pinhole_camera.h"

#include <pushflow/pose_conversions.h>

#include <cmath>

namespace pushflow::camera {

Status camera_from_msg(const msg::CameraInfo& info, PinholeCamera* camera) {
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

}  // namespace pushflow::camera

namespace pushflow::camera {

Status object_pose_in_camera(const msg::Pose& pose, const std::string& what, const Eigen::Isometry3d* T_W_C,
                             Eigen::Isometry3d* T_C_O) {
  Eigen::Isometry3d T;
  PF_RETURN_IF_ERROR(pose_from_msg(pose, what, &T));
  const std::string& frame = pose.header().frame_id();
  if (frame == frames::kCamera) {
    *T_C_O = T;
    return Status::Ok();
  }
  PF_CHECK(frame == frames::kWorld) << "its frame_id is '" << frame << "': " << what << " is T_C_O (\""
                                    << frames::kCamera << "\") or T_W_O (\"" << frames::kWorld << "\")";
  PF_CHECK(T_W_C) << what << " is in the world frame but the frame has no camera pose T_W_C to move it to the camera";
  *T_C_O = T_W_C->inverse() * T;
  return Status::Ok();
}

}  // namespace pushflow::camera
