// Tests of the SDK's geometry helpers: wrap_angle, yaw_of, PlanarPose (pushflow/planar_pose.h) and the validating
// pose read with its one tolerance (pushflow/pose_conversions.h).

#include <pushflow/planar_pose.h>
#include <pushflow/pose_conversions.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pushflow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(WrapAngle, MapsIntoTheHalfOpenIntervalMinusPiToPi) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(-3.0 * M_PI / 2.0), M_PI / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(20.0 * M_PI + 0.1), 0.1, 1e-9);
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -M_PI);
    EXPECT_LT(w, M_PI);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(WrapAngle, PlusPiMapsToMinusPiAndMinusPiStays) {
  EXPECT_EQ(wrap_angle(M_PI), -M_PI);
  EXPECT_EQ(wrap_angle(-M_PI), -M_PI);
  EXPECT_NEAR(wrap_angle(3.0 * M_PI), -M_PI, 1e-12);  // 3 * M_PI itself carries a rounding error
  EXPECT_NEAR(wrap_angle(-3.0 * M_PI), -M_PI, 1e-12);
  // Just inside the interval: unchanged, bit for bit.
  const double below_pi = std::nextafter(M_PI, 0.0);
  EXPECT_EQ(wrap_angle(below_pi), below_pi);
  EXPECT_EQ(wrap_angle(-below_pi), -below_pi);
  EXPECT_EQ(wrap_angle(0.25), 0.25);
}

TEST(WrapAngle, FloatOverloadHasTheSameRangeInFloat) {
  const float pi = static_cast<float>(M_PI);
  EXPECT_EQ(wrap_angle(pi), -pi);
  EXPECT_EQ(wrap_angle(-pi), -pi);
  EXPECT_EQ(wrap_angle(0.5f), 0.5f);
  EXPECT_NEAR(wrap_angle(3.0f * pi / 2.0f), -pi / 2.0f, 1e-6f);
  for (float a = -20.0f; a < 20.0f; a += 0.31f) {
    const float w = wrap_angle(a);
    EXPECT_GE(w, -pi);
    EXPECT_LT(w, pi);
  }
}

TEST(WrapAngle, NonFiniteGivesNaN) {
  EXPECT_TRUE(std::isnan(wrap_angle(kNaN)));
  EXPECT_TRUE(std::isnan(wrap_angle(kInf)));
}

TEST(YawOf, ReadsTheHeadingOfARotationMatrixAndOfAQuaternion) {
  for (double yaw = -3.0; yaw < 3.1; yaw += 0.5) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    EXPECT_NEAR(yaw_of(R), yaw, 1e-12);
    const Eigen::Quaterniond q(R);
    EXPECT_NEAR(yaw_of(q), yaw, 1e-12);
    EXPECT_NEAR(yaw_of(q), yaw_of(q.toRotationMatrix()), 1e-12);
  }
}

TEST(YawOf, QuaternionNeedNotBeUnitAndItsSignDoesNotMatter) {
  const double yaw = 2.5;
  const Eigen::Quaterniond q(std::cos(yaw / 2), 0, 0, std::sin(yaw / 2));
  EXPECT_NEAR(yaw_of(q), yaw, 1e-12);
  EXPECT_NEAR(yaw_of(Eigen::Quaterniond(3 * q.w(), 0, 0, 3 * q.z())), yaw, 1e-12);
  EXPECT_NEAR(yaw_of(Eigen::Quaterniond(-q.w(), 0, 0, -q.z())), yaw, 1e-12);
}

TEST(YawOf, AHalfTurnReadsPlusOrMinusPi) {
  EXPECT_NEAR(std::abs(yaw_of(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix())), M_PI, 1e-12);
  EXPECT_NEAR(std::abs(yaw_of(Eigen::Quaterniond(0, 0, 0, 1))), M_PI, 1e-12);
}

TEST(PlanarPose, DefaultsToTheOriginAndBraceInitializesInFieldOrder) {
  const PlanarPose origin;
  EXPECT_EQ(origin.x, 0.0);
  EXPECT_EQ(origin.y, 0.0);
  EXPECT_EQ(origin.theta, 0.0);
  const PlanarPose p{1.0, -2.0, 0.5};
  EXPECT_EQ(p.x, 1.0);
  EXPECT_EQ(p.y, -2.0);
  EXPECT_EQ(p.theta, 0.5);
}

msg::Quaternion quaternion(double w, double x, double y, double z) {
  msg::Quaternion q;
  q.set_w(w);
  q.set_x(x);
  q.set_y(y);
  q.set_z(z);
  return q;
}

TEST(IsRotation, AcceptsUnitQuaternionsWithinTheToleranceBoundaryIncluded) {
  EXPECT_TRUE(is_rotation(quaternion(1, 0, 0, 0)));
  EXPECT_TRUE(is_rotation(quaternion(-1, 0, 0, 0)));
  EXPECT_TRUE(is_rotation(quaternion(0.5, 0.5, 0.5, 0.5)));
  // A float32 round trip stays far inside.
  const float c = static_cast<float>(std::cos(0.3)), s = static_cast<float>(std::sin(0.3));
  EXPECT_TRUE(is_rotation(quaternion(c, 0, 0, s)));
  // Just inside and just outside the boundary, on either side of 1 (w alone, so the norm is w).
  EXPECT_EQ(kQuaternionNormTolerance, 1e-3);
  EXPECT_TRUE(is_rotation(quaternion(1.0 + 0.999e-3, 0, 0, 0)));
  EXPECT_TRUE(is_rotation(quaternion(1.0 - 0.999e-3, 0, 0, 0)));
  EXPECT_FALSE(is_rotation(quaternion(1.0 + 1.001e-3, 0, 0, 0)));
  EXPECT_FALSE(is_rotation(quaternion(1.0 - 1.001e-3, 0, 0, 0)));
}

TEST(IsRotation, RefusesZeroNonFiniteAndFarFromUnitQuaternions) {
  EXPECT_FALSE(is_rotation(quaternion(0, 0, 0, 0)));
  EXPECT_FALSE(is_rotation(quaternion(kNaN, 0, 0, 1)));
  EXPECT_FALSE(is_rotation(quaternion(1, kInf, 0, 0)));
  EXPECT_FALSE(is_rotation(quaternion(2, 0, 0, 0)));
  EXPECT_FALSE(is_rotation(quaternion(0.5, 0, 0, 0)));
}

msg::Pose pose(double x, double y, double z, const msg::Quaternion& q) {
  msg::Pose p;
  p.mutable_header()->set_frame_id("W");
  p.set_child_frame_id("R");
  p.mutable_position()->set_x(x);
  p.mutable_position()->set_y(y);
  p.mutable_position()->set_z(z);
  *p.mutable_orientation() = q;
  return p;
}

TEST(ValidatingPoseFromMsg, ReadsAGoodPoseLikeThePlainConversion) {
  const Eigen::Isometry3d T_W_R =
      Eigen::Translation3d(0.4, -1.2, 0.18) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const msg::Pose m = pose_to_msg(T_W_R, 5, "W", "R");
  Eigen::Isometry3d T;
  const Status status = pose_from_msg(m, "robot_pose", &T);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(T.isApprox(pose_from_msg(m), 0.0));
  EXPECT_TRUE(T.isApprox(T_W_R, 1e-12));
  // A quaternion off unit length within the tolerance is normalized, as by quaternion_from_msg.
  const msg::Pose off = pose(1, 2, 3, quaternion(1.0005, 0, 0, 0));
  ASSERT_TRUE(pose_from_msg(off, "robot_pose", &T).ok());
  EXPECT_TRUE(T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(check_pose(off, "robot_pose").ok());
}

TEST(ValidatingPoseFromMsg, NamesTheMessageItsFramesAndWhatIsWrong) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = 42;
  Status status = pose_from_msg(pose(1, kInf, 0, quaternion(1, 0, 0, 0)), "robot_pose", &T);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("robot_pose (W->R) has a non-finite position"), std::string::npos)
      << status.message();
  EXPECT_EQ(T.translation().x(), 42);  // left unchanged

  status = pose_from_msg(pose(0, 0, 0, quaternion(2, 0, 0, 0)), "robot_pose", &T);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("robot_pose (W->R) is not a rotation: quaternion norm 2"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("must be 1 within 0.001"), std::string::npos) << status.message();

  EXPECT_FALSE(check_pose(pose(0, 0, 0, quaternion(0, 0, 0, 0)), "truth").ok());
  EXPECT_FALSE(check_pose(pose(kNaN, 0, 0, quaternion(1, 0, 0, 0)), "truth").ok());
  EXPECT_FALSE(check_pose(pose(0, 0, 0, quaternion(1.0 + 1.001e-3, 0, 0, 0)), "truth").ok());
}

}  // namespace
}  // namespace pushflow
