#pragma once
// Conversions between the geometry messages of proto/pushflow/messages.proto and Eigen.
//
// A msg::Pose holds T_parent_child: it maps points in `child_frame_id` to `header.frame_id`, as a position (the
// child's origin in the parent frame) and an orientation quaternion (w, x, y, z). An Eigen::Isometry3d T_parent_child
// has the same meaning, so p_parent = T_parent_child * p_child holds on both sides of a conversion.
//
// The plain conversions (quaternion_from_msg, pose_from_msg(pose)) do not validate. A node that reads poses from the
// graph (sensor data, other nodes, files) reads them with the validating pose_from_msg(pose, what, &T), or checks
// them with check_pose / is_rotation, so that every node rejects the same malformed poses: non-finite numbers, or a
// quaternion whose length is not 1 within kQuaternionNormTolerance.
//
// Planar helpers (PlanarPose, wrap_angle, yaw_of) are in pushflow/planar_pose.h, included here.

#include <pushflow/frames.h>
#include <pushflow/messages.pb.h>
#include <pushflow/planar_pose.h>
#include <pushflow/status.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string>

namespace pushflow {

// How far the length of a message quaternion may be from 1 for it still to be read as a rotation:
// | |q| - 1 | <= kQuaternionNormTolerance. Wide enough for every honest writer (rounding in double, a float32
// round trip ~1e-7, six printed digits ~1e-6), narrow enough that a quaternion that is not a rotation (zero, a
// component overwritten, an unnormalized sum) is refused rather than silently normalized into some other rotation.
inline constexpr double kQuaternionNormTolerance = 1e-3;

// True when all four components are finite and | |q| - 1 | <= kQuaternionNormTolerance (the boundary included).
inline bool is_rotation(const msg::Quaternion& q) {
  const double norm = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).norm();
  return std::isfinite(norm) && std::abs(norm - 1.0) <= kQuaternionNormTolerance;
}

// Ok when the position is finite and the orientation is_rotation. Otherwise an error that starts with `what` (the
// message's name for the reader, e.g. "robot_pose") and its frames, and says which part is wrong and the values:
//   robot_pose (W->R) is not a rotation: quaternion norm 2.2 (w 2, x 0, y 0, z 0.9), must be 1 within 0.001
inline Status check_pose(const msg::Pose& pose, const std::string& what) {
  const auto& p = pose.position();
  PF_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))
      << what << " (" << pose.header().frame_id() << "->" << pose.child_frame_id()
      << ") has a non-finite position (" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  const auto& q = pose.orientation();
  PF_CHECK(is_rotation(q)) << what << " (" << pose.header().frame_id() << "->" << pose.child_frame_id()
                           << ") is not a rotation: quaternion norm "
                           << Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).norm() << " (w " << q.w() << ", x "
                           << q.x() << ", y " << q.y() << ", z " << q.z() << "), must be 1 within "
                           << kQuaternionNormTolerance;
  return Status::Ok();
}

// Reads the quaternion of a message and normalizes it, so a rotation written with rounding error, or by hand with
// any length, reads as the unit quaternion of that rotation. A zero quaternion stays zero (Eigen's normalized()).
inline Eigen::Quaterniond quaternion_from_msg(const msg::Quaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
}

// Writes the coefficients of q as they are: no normalization and no choice of sign.
inline msg::Quaternion quaternion_to_msg(const Eigen::Quaterniond& q) {
  msg::Quaternion out;
  out.set_w(q.w());
  out.set_x(q.x());
  out.set_y(q.y());
  out.set_z(q.z());
  return out;
}

// Returns T_parent_child of the message: translation from `position`, rotation from `orientation` normalized as in
// quaternion_from_msg. The header and child_frame_id are not read; the caller knows which frames it expects.
inline Eigen::Isometry3d pose_from_msg(const msg::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quaternion_from_msg(pose.orientation()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position().x(), pose.position().y(), pose.position().z());
  return T;
}

// The validating read: check_pose, then *T = pose_from_msg(pose). On an error *T is left unchanged.
inline Status pose_from_msg(const msg::Pose& pose, const std::string& what, Eigen::Isometry3d* T) {
  PF_RETURN_IF_ERROR(check_pose(pose, what));
  *T = pose_from_msg(pose);
  return Status::Ok();
}

// Returns the message of T_parent_child, stamped `stamp_ns` (graph clock, ns), with `frame_id` the parent frame
// (header.frame_id) and `child_frame_id` the child frame. The orientation is the quaternion Eigen computes from
// T.linear(), which must be a rotation; its sign is whatever Eigen's conversion gives.
inline msg::Pose pose_to_msg(const Eigen::Isometry3d& T_parent_child, int64_t stamp_ns, const std::string& frame_id,
                             const std::string& child_frame_id) {
  msg::Pose pose;
  pose.mutable_header()->set_stamp_ns(stamp_ns);
  pose.mutable_header()->set_frame_id(frame_id);
  pose.set_child_frame_id(child_frame_id);
  pose.mutable_position()->set_x(T_parent_child.translation().x());
  pose.mutable_position()->set_y(T_parent_child.translation().y());
  pose.mutable_position()->set_z(T_parent_child.translation().z());
  *pose.mutable_orientation() = quaternion_to_msg(Eigen::Quaterniond(T_parent_child.linear()));
  return pose;
}

// Returns the message of a pinhole camera without distortion: image size (px), focal lengths and principal point
// (px, pixel-centre convention) and T_R_C, the camera in the robot frame; stamped `stamp_ns`, frame "C".
inline msg::CameraInfo camera_info_to_msg(int width_px, int height_px, double fx, double fy, double cx, double cy,
                                          const Eigen::Isometry3d& T_R_C, int64_t stamp_ns) {
  msg::CameraInfo info;
  info.mutable_header()->set_stamp_ns(stamp_ns);
  info.mutable_header()->set_frame_id(frames::kCamera);
  info.set_width(static_cast<uint32_t>(width_px));
  info.set_height(static_cast<uint32_t>(height_px));
  info.set_fx(fx);
  info.set_fy(fy);
  info.set_cx(cx);
  info.set_cy(cy);
  *info.mutable_t_r_c() = pose_to_msg(T_R_C, stamp_ns, frames::kRobot, frames::kCamera);
  return info;
}

// Stamps the camera's world pose into a frame's camera: T_W_C = T_W_R T_R_C at `stamp_ns`, the frame's time.
// `info` must hold a valid T_R_C (checked; the error names it).
inline Status stamp_camera_pose(const Eigen::Isometry3d& T_W_R, int64_t stamp_ns, msg::CameraInfo* info) {
  Eigen::Isometry3d T_R_C;
  PF_RETURN_IF_ERROR(pose_from_msg(info->t_r_c(), "camera T_R_C", &T_R_C));
  *info->mutable_t_w_c() = pose_to_msg(T_W_R * T_R_C, stamp_ns, frames::kWorld, frames::kCamera);
  return Status::Ok();
}

// The camera's world pose T_W_C of a frame. An error when the frame has none (its source does not know the robot's
// pose: stamp it with the camera_pose plugin) or when it is malformed.
inline Status camera_pose_from_msg(const msg::CameraInfo& info, Eigen::Isometry3d* T_W_C) {
  PF_CHECK(info.has_t_w_c()) << "the frame has no camera pose T_W_C: its source does not know the robot's pose; "
                             << "stamp it with the camera_pose plugin (robot_pose -> T_W_C)";
  return pose_from_msg(info.t_w_c(), "camera T_W_C", T_W_C);
}

}  // namespace pushflow
