#pragma once
// The camera model of msg::CameraInfo, with the checks that keep bad data from turning into silent garbage. Poses
// are read with the SDK's validating pushflow::pose_from_msg(pose, what, &T) (pushflow/pose_conversions.h).

#include <pushflow/messages.pb.h>
#include <pushflow/pose_conversions.h>
#include <pushflow/status.h>

#include <Eigen/Geometry>

#include <string>

namespace pushflow::surface_codes {

// Ideal pinhole intrinsics (no distortion), pixel-centre convention of roi_geometry.h.
struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;

  Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  // Direction (z = 1) of the ray through image point (u, v).
  Eigen::Vector3d ray(const Eigen::Vector2d& uv) const { return {(uv.x() - cx) / fx, (uv.y() - cy) / fy, 1.0}; }
};

pushflow::Status camera_from_msg(const pushflow::msg::CameraInfo& info, PinholeCamera* camera);

}  // namespace pushflow::surface_codes
