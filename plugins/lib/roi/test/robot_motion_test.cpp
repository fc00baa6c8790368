// Carrying a box prediction to a frame's time on the robot's motion (roi/robot_motion.h).
#include "roi/robot_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::roi {
namespace {

constexpr int64_t kSecond = 1'000'000'000;

// The robot at (x, y) with heading yaw, on the ground.
Eigen::Isometry3d robot(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, 0.0;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(RobotMotion, InterpolatesBetweenFramesAndHoldsTheNewest) {
  RobotMotion motion;
  EXPECT_FALSE(motion.at(0).has_value());
  motion.add(kSecond, robot(1.0, 0.0, 0.0));
  motion.add(2 * kSecond, robot(2.0, 1.0, M_PI / 2));
  motion.add(2 * kSecond, robot(9.0, 9.0, 0.0));  // not after the newest: ignored
  EXPECT_FALSE(motion.at(kSecond - 1).has_value());
  const Eigen::Isometry3d mid = *motion.at(kSecond + kSecond / 4);
  EXPECT_NEAR(mid.translation().x(), 1.25, 1e-9);
  EXPECT_NEAR(mid.translation().y(), 0.25, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), M_PI / 8, 1e-9);
  EXPECT_TRUE(motion.at(5 * kSecond)->isApprox(robot(2.0, 1.0, M_PI / 2)));
}

TEST(RobotMotion, CarriesThePredictionAsIfTheBoxRodeOnTheBumper) {
  RobotMotion motion;
  motion.add(0, robot(0.0, 0.0, 0.0));
  motion.add(kSecond, robot(0.5, 0.0, M_PI / 2));  // drove 0.5 m and turned left a quarter
  // The box 0.7 m ahead at the start stays 0.7 m ahead: at (0.5, 0.7), turned as the robot turned.
  const Eigen::Isometry3d box = robot(0.7, 0.0, 0.1);
  const Eigen::Isometry3d carried = motion.carry(box, 0, kSecond);
  EXPECT_NEAR(carried.translation().x(), 0.5, 1e-9);
  EXPECT_NEAR(carried.translation().y(), 0.7, 1e-9);
  EXPECT_TRUE(carried.linear().isApprox(robot(0, 0, M_PI / 2 + 0.1).linear()));
  // A prediction for a time the poses do not reach is left as it is.
  EXPECT_TRUE(motion.carry(box, -kSecond, kSecond).isApprox(box));
  // A robot standing still leaves it as it is.
  RobotMotion still;
  still.add(0, robot(1.0, 2.0, 0.3));
  still.add(kSecond, robot(1.0, 2.0, 0.3));
  EXPECT_TRUE(still.carry(box, 0, kSecond).isApprox(box));
}

TEST(RobotMotion, ForgetsPosesOlderThanItsHorizon) {
  RobotMotion motion(/*horizon_s=*/1.0);
  motion.add(0, robot(0.0, 0.0, 0.0));
  motion.add(kSecond / 2, robot(0.1, 0.0, 0.0));
  motion.add(2 * kSecond, robot(0.2, 0.0, 0.0));
  EXPECT_FALSE(motion.at(kSecond / 2).has_value());
  EXPECT_TRUE(motion.at(2 * kSecond).has_value());
}

TEST(RobotMotion, TakesTheRobotFromAFramesCamera) {
  Eigen::Isometry3d T_R_C = Eigen::Isometry3d::Identity();
  T_R_C.translation() << 0.3, 0.0, 0.5;
  T_R_C.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  msg::CameraInfo camera = camera_info_to_msg(640, 360, 400, 400, 319.5, 179.5, T_R_C, 0);
  RobotMotion motion;
  motion.add_frame(0, camera);  // no T_W_C yet: ignored
  EXPECT_FALSE(motion.at(0).has_value());
  const Eigen::Isometry3d T_W_R = robot(1.0, -2.0, 0.4);
  ASSERT_TRUE(stamp_camera_pose(T_W_R, kSecond, &camera).ok());
  motion.add_frame(kSecond, camera);
  EXPECT_TRUE(motion.at(kSecond)->isApprox(T_W_R, 1e-9));
}

}  // namespace
}  // namespace pushflow::roi
