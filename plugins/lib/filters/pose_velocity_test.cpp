// The finite-difference velocities of a pose stream: a robot on a known arc, the window's span, headings across
// +-pi, and stamps that do not increase.
#include "filters/pose_velocity.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::filters {
namespace {

constexpr int64_t kMs = 1'000'000;

// A robot driving v along its heading and turning at w from (x0, y0, theta0), exactly (constant-twist arc).
PlanarPose on_arc(double t_s, double v, double w, PlanarPose start) {
  const double theta = start.theta + w * t_s;
  return {start.x + v / w * (std::sin(theta) - std::sin(start.theta)),
          start.y - v / w * (std::cos(theta) - std::cos(start.theta)), wrap_angle(theta)};
}

TEST(PoseVelocity, IsZeroUntilASecondPose) {
  PoseVelocity velocity(0.05);
  EXPECT_EQ(velocity.velocity().v_mps, 0.0);
  ASSERT_TRUE(velocity.add(0, {1, 2, 0.3}));
  EXPECT_EQ(velocity.velocity().v_mps, 0.0);
  EXPECT_EQ(velocity.velocity().w_radps, 0.0);
}

TEST(PoseVelocity, RecoversTheTwistOfAnArc) {
  PoseVelocity velocity(0.05);
  const PlanarPose start{1, 2, 0.3};
  for (int k = 0; k <= 100; ++k) ASSERT_TRUE(velocity.add(k * 10 * kMs, on_arc(k * 0.01, 0.5, 0.2, start)));
  // The chord of an arc points half-way between the two headings: its projection on the newest one over dt is
  // v sin(w dt) / (w dt), 0.5 to within 1e-5 here; the heading's change over dt is w exactly.
  EXPECT_NEAR(velocity.velocity().v_mps, 0.5, 1e-4);
  EXPECT_NEAR(velocity.velocity().w_radps, 0.2, 1e-9);
}

TEST(PoseVelocity, DifferencesSpanTheWindowNotTheWholeStream) {
  PoseVelocity velocity(0.05);
  // Still for 1 s, then 1 m/s straight along x for 0.1 s.
  for (int k = 0; k <= 100; ++k) ASSERT_TRUE(velocity.add(k * 10 * kMs, {0, 0, 0}));
  for (int k = 1; k <= 10; ++k) ASSERT_TRUE(velocity.add((1000 + 10 * k) * kMs, {0.01 * k, 0, 0}));
  EXPECT_NEAR(velocity.velocity().v_mps, 1.0, 1e-9) << "only the last 50 ms count";
  EXPECT_EQ(velocity.size(), 6u) << "the newest pose and the five within or at the window's start";
}

TEST(PoseVelocity, TheHeadingRateIsWrappedAcrossPi) {
  PoseVelocity velocity(0.01);
  ASSERT_TRUE(velocity.add(0, {0, 0, M_PI - 0.01}));
  ASSERT_TRUE(velocity.add(10 * kMs, {0, 0, -M_PI + 0.01}));
  EXPECT_NEAR(velocity.velocity().w_radps, 2.0, 1e-9) << "+0.02 rad in 10 ms, not -2 pi";
}

TEST(PoseVelocity, AStampThatDoesNotIncreaseIsRefusedAndChangesNothing) {
  PoseVelocity velocity(0.05);
  ASSERT_TRUE(velocity.add(0, {0, 0, 0}));
  ASSERT_TRUE(velocity.add(20 * kMs, {0.02, 0, 0}));
  EXPECT_FALSE(velocity.add(20 * kMs, {5, 0, 0}));
  EXPECT_FALSE(velocity.add(10 * kMs, {5, 0, 0}));
  EXPECT_NEAR(velocity.velocity().v_mps, 1.0, 1e-12);
  velocity.reset();
  EXPECT_EQ(velocity.size(), 0u);
  EXPECT_EQ(velocity.velocity().v_mps, 0.0);
}

TEST(PoseVelocity, DrivingBackwardsGivesANegativeSpeed) {
  PoseVelocity velocity(0.05);
  ASSERT_TRUE(velocity.add(0, {1, 1, M_PI / 2}));
  ASSERT_TRUE(velocity.add(100 * kMs, {1, 0.97, M_PI / 2}));
  EXPECT_NEAR(velocity.velocity().v_mps, -0.3, 1e-9);
}

}  // namespace
}  // namespace pushflow::filters
