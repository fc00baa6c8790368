// Interpolation of the common message types, used by LATEST_BEFORE inputs with `interpolate: true`.
#include <pushflow/messages.pb.h>
#include <pushflow/port_type.h>
#include <pushflow/pose_conversions.h>

#include <Eigen/Geometry>
#include <cmath>

namespace pushflow {
namespace {

double lerp(double a, double b, double alpha) { return a + (b - a) * alpha; }

// Interpolates an angle along the shorter arc.
double lerp_angle(double a, double b, double alpha) {
  const double d = wrap_angle(b - a);
  return wrap_angle(a + d * alpha);
}

msg::Header lerp_header(const msg::Header& a, const msg::Header& b, double alpha) {
  msg::Header h = a;
  h.set_stamp_ns(a.stamp_ns() + static_cast<int64_t>(std::llround((b.stamp_ns() - a.stamp_ns()) * alpha)));
  return h;
}

}  // namespace

msg::Pose interpolate_pose(const msg::Pose& a, const msg::Pose& b, double alpha) {
  msg::Pose out = a;
  *out.mutable_header() = lerp_header(a.header(), b.header(), alpha);
  out.mutable_position()->set_x(lerp(a.position().x(), b.position().x(), alpha));
  out.mutable_position()->set_y(lerp(a.position().y(), b.position().y(), alpha));
  out.mutable_position()->set_z(lerp(a.position().z(), b.position().z(), alpha));
  const Eigen::Quaterniond q =
      quaternion_from_msg(a.orientation()).slerp(alpha, quaternion_from_msg(b.orientation()));
  *out.mutable_orientation() = quaternion_to_msg(q);
  return out;
}

msg::RobotState interpolate_robot_state(const msg::RobotState& a, const msg::RobotState& b, double alpha) {
  msg::RobotState out = a;
  *out.mutable_header() = lerp_header(a.header(), b.header(), alpha);
  out.set_x(lerp(a.x(), b.x(), alpha));
  out.set_y(lerp(a.y(), b.y(), alpha));
  out.set_theta(lerp_angle(a.theta(), b.theta(), alpha));
  out.set_v(lerp(a.v(), b.v(), alpha));
  out.set_w(lerp(a.w(), b.w(), alpha));
  return out;
}

msg::ObjectState interpolate_object_state(const msg::ObjectState& a, const msg::ObjectState& b, double alpha) {
  msg::ObjectState out = a;
  *out.mutable_header() = lerp_header(a.header(), b.header(), alpha);
  out.set_x(lerp(a.x(), b.x(), alpha));
  out.set_y(lerp(a.y(), b.y(), alpha));
  out.set_theta(lerp_angle(a.theta(), b.theta(), alpha));
  out.set_vx(lerp(a.vx(), b.vx(), alpha));
  out.set_vy(lerp(a.vy(), b.vy(), alpha));
  out.set_omega(lerp(a.omega(), b.omega(), alpha));
  return out;
}

msg::Scalar interpolate_scalar(const msg::Scalar& a, const msg::Scalar& b, double alpha) {
  msg::Scalar out = a;
  *out.mutable_header() = lerp_header(a.header(), b.header(), alpha);
  out.set_value(lerp(a.value(), b.value(), alpha));
  return out;
}

}  // namespace pushflow
