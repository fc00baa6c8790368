#include "mount_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pushflow::calibrate {
namespace {

constexpr double kBoxHeightM = 0.155;  // the model frame's height in W: half the box's height above the floor

Eigen::Isometry3d pose(double x, double y, double z, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Eigen::Isometry3d planar(double x, double y, double z, double yaw) {
  return pose(x, y, z, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
}

Eigen::Quaterniond turn(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()));
}

double angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

// The simulated robot's camera mount (0.2 m ahead, 0.75 m up, pitched 30 degrees down, OpenCV axes).
Eigen::Isometry3d nominal_mount() {
  Eigen::Matrix3d R;
  const double s = std::sin(M_PI / 6), c = std::cos(M_PI / 6);
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(2) = Eigen::Vector3d(c, 0, -s);
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.2, 0, 0.75);
  return T;
}

class MountCalibration : public ::testing::Test {
 protected:
  // The mount 2 cm and 2 degrees off its drawing; the markers 3 cm and 5 degrees off the model frame.
  const Eigen::Isometry3d nominal_ = nominal_mount();
  const Eigen::Isometry3d T_R_C_ = nominal_ * pose(0.01, -0.012, 0.0125, turn(2, {1, 1, 1}));
  const Eigen::Isometry3d T_M_O_ = pose(0.02, 0.02, -0.01, turn(5, {0.2, -0.3, 0.93}));

  // n frames: the robot anywhere in the room, the box 0.8-2.2 m ahead within +-0.5 m, at any yaw; the camera's
  // estimate off by noise_m / noise_deg, and every 20th frame a wrong pose 10-30 cm off.
  std::vector<CalibrationFrame> frames(int n, double noise_m, double noise_deg, bool outliers) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> gauss(0, 1);
    std::vector<CalibrationFrame> out;
    for (int i = 0; i < n; ++i) {
      CalibrationFrame f;
      f.T_W_R = planar(3 * u(rng), 3 * u(rng), 0, M_PI * u(rng));
      const Eigen::Isometry3d T_W_O = f.T_W_R * planar(1.5 + 0.7 * u(rng), 0.5 * u(rng), kBoxHeightM, M_PI * u(rng));
      f.T_W_M = T_W_O * T_M_O_.inverse();
      Eigen::Isometry3d T_C_O = T_R_C_.inverse() * f.T_W_R.inverse() * T_W_O;
      const Eigen::Vector3d axis(gauss(rng), gauss(rng), gauss(rng));
      T_C_O = T_C_O * pose(noise_m * gauss(rng), noise_m * gauss(rng), noise_m * gauss(rng),
                           turn(noise_deg * gauss(rng), axis));
      if (outliers && i % 20 == 0) T_C_O.translation() += Eigen::Vector3d(0.1 + 0.2 * std::abs(u(rng)), 0, 0.1);
      f.T_C_O = T_C_O;
      out.push_back(f);
    }
    return out;
  }

  CalibrationOptions options() const {
    CalibrationOptions o;
    o.object_height_m = kBoxHeightM;
    return o;
  }
};

TEST_F(MountCalibration, RecoversTheMountAndTheMarkerOffsetFromNoisyFramesWithOutliers) {
  CalibrationResult r;
  ASSERT_TRUE(calibrate_mount(frames(400, 0.005, 0.5, /*outliers=*/true), nominal_, Eigen::Isometry3d::Identity(),
                              options(), &r)
                  .ok());
  // 5 mm and 0.5 degrees of noise a frame (0.5 degrees is 13 mm at 1.5 m), over 400 frames.
  EXPECT_LT((r.T_R_C.translation() - T_R_C_.translation()).norm(), 0.002) << r.iterations << " iterations";
  EXPECT_LT(angle_deg(r.T_R_C, T_R_C_), 0.1);
  EXPECT_LT((r.T_M_O.translation() - T_M_O_.translation()).norm(), 0.002);
  EXPECT_LT(angle_deg(r.T_M_O, T_M_O_), 0.1);
  ASSERT_EQ(r.before.size(), 400u);
  ASSERT_EQ(r.after.size(), 400u);
  // The fit explains the good frames and weighs the wrong ones down.
  EXPECT_LT(r.after[1].translation_m, 0.02);
  EXPECT_GT(r.before[1].translation_m, r.after[1].translation_m);
  EXPECT_LT(r.after[0].weight, 0.5);   // frame 0 is one of the wrong poses
  EXPECT_DOUBLE_EQ(r.after[1].weight, 1.0);
  EXPECT_GT(r.conditioning, 1e-3);
}

TEST_F(MountCalibration, ExactFramesGiveTheExactAnswer) {
  CalibrationResult r;
  ASSERT_TRUE(
      calibrate_mount(frames(50, 0, 0, false), nominal_, Eigen::Isometry3d::Identity(), options(), &r).ok());
  EXPECT_LT((r.T_R_C.translation() - T_R_C_.translation()).norm(), 1e-6);
  EXPECT_LT(angle_deg(r.T_R_C, T_R_C_), 1e-4);
  EXPECT_LT((r.T_M_O.translation() - T_M_O_.translation()).norm(), 1e-6);
  for (const FrameResidual& f : r.after) EXPECT_LT(f.translation_m, 1e-6);
}

TEST_F(MountCalibration, WithoutTheFloorTheHeightIsNotSeen) {
  // Planar motion leaves one direction open: camera and marker offset raised together. Without the box's height on
  // the floor, the fit reports that direction as unconstrained.
  CalibrationOptions o = options();
  o.height_weight = 0;
  CalibrationResult r;
  ASSERT_TRUE(calibrate_mount(frames(50, 0, 0, false), nominal_, Eigen::Isometry3d::Identity(), o, &r).ok());
  EXPECT_LT(r.conditioning, 1e-4);
  for (const FrameResidual& f : r.after) EXPECT_LT(f.translation_m, 1e-5);  // it fits, with any height
}

TEST_F(MountCalibration, TooFewFramesAreAnError) {
  CalibrationResult r;
  const Status s = calibrate_mount(frames(11, 0, 0, false), nominal_, Eigen::Isometry3d::Identity(), options(), &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("at least 12 frames with a pose, got 11"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow::calibrate
