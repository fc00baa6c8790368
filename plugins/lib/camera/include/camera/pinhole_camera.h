#pragma once
// The one camera model: an ideal pinhole (no distortion) with its image size, read from a frame's msg::CameraInfo
// with the checks that keep bad data from turning into silent garbage. Every stage that projects or back-projects
// (the RoI, the code maps, PnP, the simulator's renderer, the BOP writer) uses it.
//
// Pixel convention (OpenCV's, and the one K projects into): integer coordinates are pixel centres, so pixel
// (col c, row r) covers [c - 0.5, c + 0.5) x [r - 0.5, r + 0.5). Camera frame C: x right, y down, z forward.

#include <pushflow/messages.pb.h>
#include <pushflow/status.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace pushflow::camera {

struct PinholeCamera {
  double fx = 0, fy = 0;      // focal lengths, px
  double cx = 0, cy = 0;      // principal point, px (pixel-centre convention)
  int width = 0, height = 0;  // image size, px (0 where a user needs no image size)

  // pixel = (fx X/Z + cx, fy Y/Z + cy) of a point (X, Y, Z) in C.
  Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  // Direction (z = 1) of the ray through image point (u, v).
  Eigen::Vector3d ray(const Eigen::Vector2d& uv) const { return {(uv.x() - cx) / fx, (uv.y() - cy) / fy, 1.0}; }
  Eigen::Matrix3d K() const {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
};

// Reads K and the image size of a frame's camera: an error when the focal lengths are not finite and positive or the
// principal point is not finite.
pushflow::Status camera_from_msg(const pushflow::msg::CameraInfo& info, PinholeCamera* camera);

// An object pose given in the camera frame (header.frame_id "C": T_C_O) or in the world ("W": T_W_O, moved into the
// camera with the frame's T_W_C, null when the frame has none), as T_C_O. Errors: the pose is malformed (the message
// names it by `what`), another frame_id, or a world pose without T_W_C.
pushflow::Status object_pose_in_camera(const pushflow::msg::Pose& pose, const std::string& what,
                                       const Eigen::Isometry3d* T_W_C, Eigen::Isometry3d* T_C_O);

}  // namespace pushflow::camera
