#include "ros_messages/ros_messages.h"

#include <pushflow/pose_conversions.h>

#include <array>
#include <cmath>

namespace pushflow::ros_messages {
namespace {

// The planar axes in ROS's 6 x 6 covariances (x, y, z, rot x, rot y, rot z).
constexpr std::array<int, 3> kPoseAxes = {0, 1, 5};  // x, y, yaw
constexpr std::array<int, 2> kTwistAxes = {0, 5};    // v = linear x, w = angular z

// The block of `full` over `axes`, row-major; empty when it is all zeros (unknown). Error for a non-finite entry or
// a negative variance.
template <size_t N>
Status pick_covariance(const boost::array<double, 36>& full, const std::array<int, N>& axes, const std::string& what,
                       const char* name, google::protobuf::RepeatedField<double>* out) {
  out->Clear();
  bool known = false;
  for (int r : axes) {
    for (int c : axes) {
      const double v = full[6 * r + c];
      PF_CHECK(std::isfinite(v)) << what << ": " << name << " covariance has a non-finite entry (" << v << " at row "
                                 << r << ", column " << c << ")";
      if (r == c) {
        PF_CHECK(v >= 0) << what << ": " << name << " covariance has a negative variance (" << v << " at row " << r
                         << ")";
      }
      known = known || v != 0;
      out->Add(v);
    }
  }
  if (!known) out->Clear();
  return Status::Ok();
}

template <size_t N>
Status place_covariance(const google::protobuf::RepeatedField<double>& planar, const std::array<int, N>& axes,
                        const char* name, boost::array<double, 36>* full) {
  full->fill(0.0);
  if (planar.empty()) return Status::Ok();
  PF_CHECK(planar.size() == static_cast<int>(N * N))
      << name << " covariance has " << planar.size() << " entries, not " << N * N << " (" << N << " x " << N
      << ") or none";
  for (size_t r = 0; r < N; ++r)
    for (size_t c = 0; c < N; ++c) (*full)[6 * axes[r] + axes[c]] = planar[static_cast<int>(N * r + c)];
  return Status::Ok();
}

}  // namespace

Status from_ros_odometry(const nav_msgs::Odometry& odometry, const std::string& what, msg::Odometry* out) {
  msg::RobotState state;  // the planar pose and twist, checked as for a robot state
  PF_RETURN_IF_ERROR(from_ros_odometry(odometry, what, &state));
  msg::Odometry m;
  *m.mutable_header() = state.header();
  m.set_child_frame_id(odometry.child_frame_id);
  m.set_x(state.x());
  m.set_y(state.y());
  m.set_theta(state.theta());
  m.set_v(state.v());
  m.set_w(state.w());
  PF_RETURN_IF_ERROR(pick_covariance(odometry.pose.covariance, kPoseAxes, what, "pose", m.mutable_pose_covariance()));
  PF_RETURN_IF_ERROR(
      pick_covariance(odometry.twist.covariance, kTwistAxes, what, "twist", m.mutable_twist_covariance()));
  *out = std::move(m);
  return Status::Ok();
}

Status to_ros_odometry(const msg::Odometry& odometry, nav_msgs::Odometry* out) {
  PF_CHECK(std::isfinite(odometry.x()) && std::isfinite(odometry.y()) && std::isfinite(odometry.theta()) &&
           std::isfinite(odometry.v()) && std::isfinite(odometry.w()))
      << "odometry has a non-finite value (x " << odometry.x() << ", y " << odometry.y() << ", theta "
      << odometry.theta() << ", v " << odometry.v() << ", w " << odometry.w() << ")";
  nav_msgs::Odometry m;
  PF_RETURN_IF_ERROR(to_ros_header(odometry.header(), &m.header));
  m.child_frame_id = odometry.child_frame_id();
  m.pose.pose.position.x = odometry.x();
  m.pose.pose.position.y = odometry.y();
  m.pose.pose.orientation.w = std::cos(odometry.theta() / 2);
  m.pose.pose.orientation.z = std::sin(odometry.theta() / 2);
  m.twist.twist.linear.x = odometry.v();
  m.twist.twist.angular.z = odometry.w();
  PF_RETURN_IF_ERROR(place_covariance(odometry.pose_covariance(), kPoseAxes, "pose", &m.pose.covariance));
  PF_RETURN_IF_ERROR(place_covariance(odometry.twist_covariance(), kTwistAxes, "twist", &m.twist.covariance));
  *out = std::move(m);
  return Status::Ok();
}

Status from_ros_imu(const sensor_msgs::Imu& imu, const std::string& what, msg::Imu* out) {
  PF_CHECK(imu.angular_velocity_covariance[0] != -1)
      << what << ": the IMU message has no angular velocity (angular_velocity_covariance[0] is -1)";
  const auto& r = imu.angular_velocity;
  PF_CHECK(std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z))
      << what << ": angular velocity has a non-finite value (" << r.x << ", " << r.y << ", " << r.z << ")";
  const double variance = imu.angular_velocity_covariance[8];
  PF_CHECK(std::isfinite(variance) && variance >= 0)
      << what << ": angular velocity variance about z is " << variance << " (angular_velocity_covariance[8])";
  msg::Imu m;
  *m.mutable_header() = from_ros_header(imu.header);
  m.mutable_angular_velocity()->set_x(r.x);
  m.mutable_angular_velocity()->set_y(r.y);
  m.mutable_angular_velocity()->set_z(r.z);
  m.set_angular_velocity_variance(variance);
  *out = std::move(m);
  return Status::Ok();
}

Status to_ros_imu(const msg::Imu& imu, sensor_msgs::Imu* out) {
  const auto& r = imu.angular_velocity();
  const double variance = imu.angular_velocity_variance();
  PF_CHECK(std::isfinite(r.x()) && std::isfinite(r.y()) && std::isfinite(r.z()) && std::isfinite(variance) &&
           variance >= 0)
      << "IMU reading has a non-finite value or a negative variance (angular velocity " << r.x() << ", " << r.y()
      << ", " << r.z() << "; variance " << variance << ")";
  sensor_msgs::Imu m;
  PF_RETURN_IF_ERROR(to_ros_header(imu.header(), &m.header));
  m.angular_velocity.x = r.x();
  m.angular_velocity.y = r.y();
  m.angular_velocity.z = r.z();
  for (int i : {0, 4, 8}) m.angular_velocity_covariance[i] = variance;
  m.orientation_covariance[0] = -1;
  m.linear_acceleration_covariance[0] = -1;
  *out = std::move(m);
  return Status::Ok();
}

}  // namespace pushflow::ros_messages
