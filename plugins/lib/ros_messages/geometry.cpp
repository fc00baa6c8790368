#include "ros_messages/ros_messages.h"

#include <pushflow/pose_conversions.h>

#include <cmath>

namespace pushflow::ros_messages {
namespace {

std::string strip_slash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

bool finite(double a, double b, double c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

void to_ros_point_quaternion(const msg::Pose& pose, geometry_msgs::Point* p, geometry_msgs::Quaternion* q) {
  p->x = pose.position().x();
  p->y = pose.position().y();
  p->z = pose.position().z();
  q->x = pose.orientation().x();
  q->y = pose.orientation().y();
  q->z = pose.orientation().z();
  q->w = pose.orientation().w();
}

// Builds the pose from ROS parts and checks it as every node would.
Status pose_from_parts(const std_msgs::Header& header, const std::string& child_frame_id, double px, double py,
                       double pz, const geometry_msgs::Quaternion& q, const std::string& what, msg::Pose* out) {
  msg::Pose pose;
  *pose.mutable_header() = from_ros_header(header);
  pose.set_child_frame_id(child_frame_id);
  pose.mutable_position()->set_x(px);
  pose.mutable_position()->set_y(py);
  pose.mutable_position()->set_z(pz);
  pose.mutable_orientation()->set_w(q.w);
  pose.mutable_orientation()->set_x(q.x);
  pose.mutable_orientation()->set_y(q.y);
  pose.mutable_orientation()->set_z(q.z);
  PF_RETURN_IF_ERROR(check_pose(pose, what));
  *out = std::move(pose);
  return Status::Ok();
}

}  // namespace

Status to_ros_camera_info(const msg::CameraInfo& camera, sensor_msgs::CameraInfo* out) {
  PF_RETURN_IF_ERROR(to_ros_header(camera.header(), &out->header));
  out->width = camera.width();
  out->height = camera.height();
  out->distortion_model = "plumb_bob";
  out->D.assign(5, 0.0);
  out->K = {camera.fx(), 0.0, camera.cx(), 0.0, camera.fy(), camera.cy(), 0.0, 0.0, 1.0};
  out->R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  out->P = {camera.fx(), 0.0, camera.cx(), 0.0, 0.0, camera.fy(), camera.cy(), 0.0, 0.0, 0.0, 1.0, 0.0};
  return Status::Ok();
}

Status from_ros_camera_info(const sensor_msgs::CameraInfo& info, const std::string& what, msg::CameraInfo* camera) {
  const auto& K = info.K;
  for (double k : K) PF_CHECK(std::isfinite(k)) << what << ": camera matrix K has a non-finite entry";
  PF_CHECK(K[0] > 0 && K[4] > 0) << what << ": camera matrix K is not a calibration (fx " << K[0] << ", fy " << K[4]
                                 << "; both must be positive)";
  PF_CHECK(info.width > 0 && info.height > 0)
      << what << ": camera image size is " << info.width << " x " << info.height;
  for (double d : info.D)
    PF_CHECK(d == 0.0) << what << ": distortion coefficients are not zero (model '" << info.distortion_model
                       << "'): the project's camera is a pinhole, give it rectified images and their CameraInfo";
  *camera->mutable_header() = from_ros_header(info.header);
  camera->set_width(info.width);
  camera->set_height(info.height);
  camera->set_fx(K[0]);
  camera->set_fy(K[4]);
  camera->set_cx(K[2]);
  camera->set_cy(K[5]);
  return Status::Ok();
}

Status to_ros_pose(const msg::Pose& pose, geometry_msgs::PoseStamped* out) {
  PF_RETURN_IF_ERROR(to_ros_header(pose.header(), &out->header));
  to_ros_point_quaternion(pose, &out->pose.position, &out->pose.orientation);
  return Status::Ok();
}

Status from_ros_pose(const geometry_msgs::PoseStamped& pose, const std::string& child_frame_id,
                     const std::string& what, msg::Pose* out) {
  const auto& p = pose.pose.position;
  return pose_from_parts(pose.header, child_frame_id, p.x, p.y, p.z, pose.pose.orientation, what, out);
}

Status to_ros_odometry(const msg::Pose& pose, nav_msgs::Odometry* out) {
  PF_RETURN_IF_ERROR(to_ros_header(pose.header(), &out->header));
  out->child_frame_id = pose.child_frame_id();
  to_ros_point_quaternion(pose, &out->pose.pose.position, &out->pose.pose.orientation);
  out->twist.twist = geometry_msgs::Twist();
  return Status::Ok();
}

Status to_ros_odometry(const msg::RobotState& state, const std::string& child_frame_id, nav_msgs::Odometry* out) {
  PF_CHECK(finite(state.x(), state.y(), state.theta()) && std::isfinite(state.v()) && std::isfinite(state.w()))
      << "robot state has a non-finite value (x " << state.x() << ", y " << state.y() << ", theta " << state.theta()
      << ", v " << state.v() << ", w " << state.w() << ")";
  PF_RETURN_IF_ERROR(to_ros_header(state.header(), &out->header));
  out->child_frame_id = child_frame_id;
  out->pose.pose.position.x = state.x();
  out->pose.pose.position.y = state.y();
  out->pose.pose.position.z = 0.0;
  out->pose.pose.orientation.w = std::cos(state.theta() / 2);
  out->pose.pose.orientation.x = 0.0;
  out->pose.pose.orientation.y = 0.0;
  out->pose.pose.orientation.z = std::sin(state.theta() / 2);
  out->twist.twist = geometry_msgs::Twist();
  out->twist.twist.linear.x = state.v();
  out->twist.twist.angular.z = state.w();
  return Status::Ok();
}

Status from_ros_odometry(const nav_msgs::Odometry& odometry, const std::string& what, msg::Pose* out) {
  const auto& p = odometry.pose.pose.position;
  return pose_from_parts(odometry.header, odometry.child_frame_id, p.x, p.y, p.z, odometry.pose.pose.orientation,
                         what, out);
}

Status from_ros_odometry(const nav_msgs::Odometry& odometry, const std::string& what, msg::RobotState* out) {
  msg::Pose pose;
  PF_RETURN_IF_ERROR(from_ros_odometry(odometry, what, &pose));
  const double v = odometry.twist.twist.linear.x;
  const double w = odometry.twist.twist.angular.z;
  PF_CHECK(std::isfinite(v) && std::isfinite(w)) << what << ": twist has a non-finite value (v " << v << ", w " << w
                                                 << ")";
  msg::RobotState state;
  *state.mutable_header() = pose.header();
  state.set_x(pose.position().x());
  state.set_y(pose.position().y());
  state.set_theta(yaw_of(quaternion_from_msg(pose.orientation())));
  state.set_v(v);
  state.set_w(w);
  *out = std::move(state);
  return Status::Ok();
}

Status append_ros_transform(const msg::Pose& pose, tf2_msgs::TFMessage* out) {
  geometry_msgs::TransformStamped t;
  PF_RETURN_IF_ERROR(to_ros_header(pose.header(), &t.header));
  t.child_frame_id = pose.child_frame_id();
  t.transform.translation.x = pose.position().x();
  t.transform.translation.y = pose.position().y();
  t.transform.translation.z = pose.position().z();
  t.transform.rotation.x = pose.orientation().x();
  t.transform.rotation.y = pose.orientation().y();
  t.transform.rotation.z = pose.orientation().z();
  t.transform.rotation.w = pose.orientation().w();
  out->transforms.push_back(std::move(t));
  return Status::Ok();
}

Status from_ros_tf(const tf2_msgs::TFMessage& tf, const std::string& child_frame_id,
                   const std::string& parent_frame_id, const std::string& what, msg::Pose* out, bool* found) {
  *found = false;
  const geometry_msgs::TransformStamped* match = nullptr;
  for (const auto& t : tf.transforms) {
    if (strip_slash(t.child_frame_id) != strip_slash(child_frame_id)) continue;
    if (!parent_frame_id.empty() && strip_slash(t.header.frame_id) != strip_slash(parent_frame_id)) continue;
    match = &t;
  }
  if (!match) return Status::Ok();
  const auto& p = match->transform.translation;
  PF_RETURN_IF_ERROR(pose_from_parts(match->header, match->child_frame_id, p.x, p.y, p.z, match->transform.rotation,
                                     what, out));
  *found = true;
  return Status::Ok();
}

Status to_ros_twist(const msg::Control& control, geometry_msgs::Twist* out) {
  PF_CHECK(std::isfinite(control.v()) && std::isfinite(control.w()))
      << "command has a non-finite value (v " << control.v() << ", w " << control.w() << ")";
  *out = geometry_msgs::Twist();
  out->linear.x = control.v();
  out->angular.z = control.w();
  return Status::Ok();
}

Status from_ros_twist(const geometry_msgs::Twist& twist, int64_t stamp_ns, const std::string& what,
                      msg::Control* out) {
  PF_CHECK(std::isfinite(twist.linear.x) && std::isfinite(twist.angular.z))
      << what << ": twist has a non-finite value (linear.x " << twist.linear.x << ", angular.z " << twist.angular.z
      << ")";
  msg::Control control;
  control.mutable_header()->set_stamp_ns(stamp_ns);
  control.set_v(twist.linear.x);
  control.set_w(twist.angular.z);
  *out = std::move(control);
  return Status::Ok();
}

}  // namespace pushflow::ros_messages
