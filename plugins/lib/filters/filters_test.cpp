// Tests of the planar pose filters: the motion models, and that each filter recovers the velocities
// of a body from noisy pose measurements and stays statistically consistent.

#include "filters/body_velocity_ukf.h"
#include "filters/constant_velocity_kf.h"
#include "filters/planar_pose_filter.h"

#include <pushflow/planar_pose.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace pushflow::filters {
namespace {

TEST(BodyVelocityUkfModel, StraightLineWithoutTurn) {
  BodyVelocityUkf::State s;
  s << 1.0, 2.0, M_PI / 2, 0.5, 0.1, 0.0;  // heading +y, forward 0.5 m/s, sideways (towards -x) 0.1 m/s
  const auto next = BodyVelocityUkf::propagate(s, 2.0);
  EXPECT_NEAR(next(0), 1.0 - 0.2, 1e-12);
  EXPECT_NEAR(next(1), 2.0 + 1.0, 1e-12);
  EXPECT_NEAR(next(2), M_PI / 2, 1e-12);
  EXPECT_EQ(next.tail<3>(), s.tail<3>());
}

TEST(BodyVelocityUkfModel, QuarterCircleMatchesGeometry) {
  // Forward 1 m/s turning left at 1 rad/s: a circle of radius 1 centred at (0, 1).
  BodyVelocityUkf::State s;
  s << 0.0, 0.0, 0.0, 1.0, 0.0, 1.0;
  const auto next = BodyVelocityUkf::propagate(s, M_PI / 2);
  EXPECT_NEAR(next(0), 1.0, 1e-12);
  EXPECT_NEAR(next(1), 1.0, 1e-12);
  EXPECT_NEAR(next(2), M_PI / 2, 1e-12);
  // The series branch near zero turn agrees with the closed form.
  s(5) = 1e-6;
  const auto tiny = BodyVelocityUkf::propagate(s, 1.0);
  EXPECT_NEAR(tiny(0), 1.0, 1e-9);
  EXPECT_NEAR(tiny(1), 0.5e-6, 1e-9);
}

// ---------------------------------------------------------------------------------------------------------------
// Filters on simulated motion.

struct Truth {
  Vector3 pose;      // x, y, theta (theta unwrapped)
  Vector3 velocity;  // vx, vy, omega in W
};
using Trajectory = std::function<Truth(double t_s)>;

// Constant world velocity while spinning: what the linear KF assumes.
Truth translating_and_spinning(double t) {
  return {Vector3(0.3 + 0.25 * t, -0.1 - 0.15 * t, 0.4 + 0.3 * t), Vector3(0.25, -0.15, 0.3)};
}

// Constant body velocity on a circle (radius 0.6 m at 0.3 m/s): what the UKF assumes.
Truth circling(double t) {
  const double speed = 0.3, omega = 0.5, radius = speed / omega, heading = omega * t;
  return {Vector3(radius * std::sin(heading), radius * (1.0 - std::cos(heading)), heading),
          Vector3(speed * std::cos(heading), speed * std::sin(heading), omega)};
}

struct RunResult {
  PlanarMotion last;
  Truth truth;
  Vector3 mean_abs_velocity_error = Vector3::Zero();  // over the second half of the run
  double mean_nis = 0.0;                              // over the second half of the run
};

RunResult run_filter(FilterKind kind, const Trajectory& trajectory, const NoiseModel& noise, double rate_hz,
                     int steps, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  auto measure = [&](const Truth& t) {
    return Vector3(t.pose(0) + noise.position_std_m * unit(rng), t.pose(1) + noise.position_std_m * unit(rng),
                   wrap_angle(t.pose(2) + noise.yaw_std_rad * unit(rng)));
  };
  const double dt = 1.0 / rate_hz;
  auto filter = make_filter(kind, noise);
  filter->initialize(measure(trajectory(0.0)));
  RunResult r;
  int tail = 0;
  for (int k = 1; k <= steps; ++k) {
    r.truth = trajectory(k * dt);
    const Vector3 z = measure(r.truth);
    EXPECT_TRUE(filter->predict(dt));
    const double nis = filter->innovation(z).normalized_squared();
    EXPECT_TRUE(filter->update(z));
    r.last = filter->estimate();
    if (k > steps / 2) {
      r.mean_abs_velocity_error += (r.last.velocity - r.truth.velocity).cwiseAbs();
      r.mean_nis += nis;
      ++tail;
    }
  }
  r.mean_abs_velocity_error /= tail;
  r.mean_nis /= tail;
  return r;
}

NoiseModel test_noise() {
  NoiseModel n;
  n.position_std_m = 0.005;
  n.yaw_std_rad = 0.01;
  n.accel_std_mps2 = 0.1;
  n.angular_accel_std_radps2 = 0.1;
  return n;
}

class EachFilter : public ::testing::TestWithParam<FilterKind> {};

TEST_P(EachFilter, RecoversConstantLinearAndAngularVelocity) {
  const RunResult r = run_filter(GetParam(), translating_and_spinning, test_noise(), 15.0, 150, 1);
  EXPECT_LT(r.mean_abs_velocity_error(0), 0.02);
  EXPECT_LT(r.mean_abs_velocity_error(1), 0.02);
  EXPECT_LT(r.mean_abs_velocity_error(2), 0.03);
  EXPECT_NEAR(r.last.pose(0), r.truth.pose(0), 0.01);
  EXPECT_NEAR(r.last.pose(1), r.truth.pose(1), 0.01);
  EXPECT_NEAR(wrap_angle(r.last.pose(2) - r.truth.pose(2)), 0.0, 0.02);
}

TEST_P(EachFilter, TracksHeadingAcrossPlusMinusPi) {
  // 20 s at 0.5 rad/s turns 10 rad: theta wraps past +pi at least once while the estimate must stay continuous.
  const RunResult r = run_filter(GetParam(), circling, test_noise(), 15.0, 300, 2);
  EXPECT_LT(r.mean_abs_velocity_error(2), 0.03) << "omega estimate broken by the wrap";
  EXPECT_GE(r.last.pose(2), -M_PI);
  EXPECT_LT(r.last.pose(2), M_PI);
  EXPECT_NEAR(wrap_angle(r.last.pose(2) - r.truth.pose(2)), 0.0, 0.03);
}

TEST_P(EachFilter, InnovationIsConsistentWithItsCovariance) {
  // For a filter whose model matches the data, the normalised innovation squared averages the measurement
  // dimension (3).
  const RunResult r = run_filter(GetParam(), GetParam() == FilterKind::kConstantVelocityKf ? translating_and_spinning
                                                                                           : circling,
                                 test_noise(), 30.0, 1200, 3);
  EXPECT_GT(r.mean_nis, 2.4);
  EXPECT_LT(r.mean_nis, 3.6);
}

TEST_P(EachFilter, FarMeasurementHasLargeMahalanobisDistance) {
  auto filter = make_filter(GetParam(), test_noise());
  filter->initialize(Vector3(0, 0, 0));
  ASSERT_TRUE(filter->predict(0.1));
  EXPECT_LT(filter->innovation(Vector3(0.005, 0.0, 0.0)).normalized_squared(), 16.0);
  // 1 m off with a position std of about sqrt(0.005^2 + (0.5 m/s * 0.1 s)^2) = 0.05 m: about 20 sigma.
  EXPECT_GT(filter->innovation(Vector3(1.0, 0.0, 0.0)).normalized_squared(), 300.0);
  // The yaw residual is wrapped: pi - 0.01 and -pi + 0.01 are 0.02 rad apart, not 2 pi.
  filter->initialize(Vector3(0, 0, M_PI - 0.01));
  const Innovation across = filter->innovation(Vector3(0, 0, -M_PI + 0.01));
  EXPECT_NEAR(across.residual(2), 0.02, 1e-12);
}

TEST_P(EachFilter, ZeroDtPredictionChangesNothing) {
  auto filter = make_filter(GetParam(), test_noise());
  filter->initialize(Vector3(1, 2, 3));
  ASSERT_TRUE(filter->predict(0.1));
  ASSERT_TRUE(filter->update(Vector3(1.02, 2.0, 3.0)));
  const PlanarMotion before = filter->estimate();
  ASSERT_TRUE(filter->predict(0.0));
  const PlanarMotion after = filter->estimate();
  EXPECT_TRUE(after.pose.isApprox(before.pose, 1e-12));
  EXPECT_TRUE(after.velocity.isApprox(before.velocity, 1e-9));
  EXPECT_TRUE(after.pose_covariance.isApprox(before.pose_covariance, 1e-9));
}

TEST_P(EachFilter, VelocityUncertaintyShrinksWithMeasurements) {
  const NoiseModel noise = test_noise();
  auto filter = make_filter(GetParam(), noise);
  filter->initialize(Vector3(0, 0, 0));
  const double initial_std = std::sqrt(filter->estimate().velocity_covariance(0, 0));
  EXPECT_NEAR(initial_std, noise.initial_velocity_std_mps, 1e-12);
  for (int k = 1; k <= 6; ++k) {
    ASSERT_TRUE(filter->predict(1.0 / 15.0));
    ASSERT_TRUE(filter->update(Vector3(0, 0, 0)));
  }
  EXPECT_LT(std::sqrt(filter->estimate().velocity_covariance(0, 0)), 0.2 * initial_std);
}

INSTANTIATE_TEST_SUITE_P(Filters, EachFilter,
                         ::testing::Values(FilterKind::kConstantVelocityKf, FilterKind::kBodyVelocityUkf),
                         [](const auto& info) {
                           return info.param == FilterKind::kConstantVelocityKf ? std::string("Kf")
                                                                                : std::string("Ukf");
                         });

TEST(BodyVelocityUkf, BeatsLinearKfOnATightTurn) {
  // A 0.3 m radius turn: the world velocity rotates quickly, which the linear model can only follow through its
  // process noise; the body-frame model predicts it.
  auto tight_circle = [](double t) {
    const double speed = 0.3, omega = 1.0, radius = speed / omega, heading = omega * t;
    return Truth{Vector3(radius * std::sin(heading), radius * (1.0 - std::cos(heading)), heading),
                 Vector3(speed * std::cos(heading), speed * std::sin(heading), omega)};
  };
  const RunResult kf = run_filter(FilterKind::kConstantVelocityKf, tight_circle, test_noise(), 8.0, 80, 4);
  const RunResult ukf = run_filter(FilterKind::kBodyVelocityUkf, tight_circle, test_noise(), 8.0, 80, 4);
  EXPECT_LT(ukf.mean_abs_velocity_error.head<2>().sum(), 0.8 * kf.mean_abs_velocity_error.head<2>().sum());
}

}  // namespace
}  // namespace pushflow::filters
