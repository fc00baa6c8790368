// Tests of the data-collection pushing policy: determinism, piecewise-constant segments, the contact guard, goal
// steering and the mix of segment kinds.
#include "push_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace pushflow::push_driver;

namespace {

// The box centred 0.66 m in front of the robot (bumper contact for the reference robot and box).
ObjectPlanar box_ahead(const RobotPlanar& robot, double bearing_rad = 0.0, double distance_m = 0.66) {
  return {robot.x + distance_m * std::cos(robot.theta + bearing_rad),
          robot.y + distance_m * std::sin(robot.theta + bearing_rad), 0.0};
}

}  // namespace

TEST(PushPolicy, SameSeedGivesSameCommandsAndAnotherSeedDiffers) {
  PushPolicy a(PushPolicyOptions{}, 7), b(PushPolicyOptions{}, 7), c(PushPolicyOptions{}, 8);
  int differing = 0;
  for (int k = 0; k < 100; ++k) {
    const RobotPlanar robot{0.1 * k, 0.0, 0.01 * k};
    const ObjectPlanar object = box_ahead(robot, 0.05);
    const PushCommand ca = a.step(0.1 * k, robot, object), cb = b.step(0.1 * k, robot, object);
    EXPECT_EQ(ca.v_mps, cb.v_mps);
    EXPECT_EQ(ca.w_radps, cb.w_radps);
    const PushCommand cc = c.step(0.1 * k, robot, object);
    differing += (cc.v_mps != ca.v_mps);
  }
  EXPECT_GT(differing, 50);
}

TEST(PushPolicy, CommandsArePiecewiseConstantWithinSegmentBounds) {
  PushPolicyOptions options;
  options.p_goal = 0.0;  // explore and straight segments only: constant commands while the box stays centred
  PushPolicy policy(options, 3);
  const RobotPlanar robot{0, 0, 0};
  const ObjectPlanar object = box_ahead(robot);
  double last_change_s = 0.0;
  PushCommand last = policy.step(0.0, robot, object);
  int changes = 0;
  for (int k = 1; k <= 600; ++k) {  // 60 s at 10 Hz
    const double t_s = 0.1 * k;
    const PushCommand command = policy.step(t_s, robot, object);
    EXPECT_GE(command.v_mps, options.v_min_mps);
    EXPECT_LE(command.v_mps, options.v_max_mps);
    EXPECT_LE(std::abs(command.w_radps), options.w_explore_max_radps);
    if (command.v_mps != last.v_mps || command.w_radps != last.w_radps) {
      const double segment_s = t_s - last_change_s;
      EXPECT_GE(segment_s, options.segment_min_s - 1e-9);
      EXPECT_LE(segment_s, options.segment_max_s + 0.1 + 1e-9);  // + one control step of quantization
      last_change_s = t_s;
      ++changes;
    }
    last = command;
  }
  EXPECT_GT(changes, 60 / options.segment_max_s);
}

TEST(PushPolicy, ContactTermTurnsTowardASlidingBoxAndTheGuardTakesOverBeyondTheLimit) {
  PushPolicyOptions options;
  options.p_goal = 0.0;
  options.p_straight = 1.0;  // w = 0 apart from the contact term
  PushPolicy policy(options, 1);
  const RobotPlanar robot{1.0, 2.0, 0.7};
  EXPECT_NEAR(policy.step(0.0, robot, box_ahead(robot)).w_radps, 0.0, 1e-12);
  const PushCommand left = policy.step(0.1, robot, box_ahead(robot, 0.3));
  EXPECT_NEAR(left.w_radps, options.k_contact * 0.3, 1e-9);
  EXPECT_EQ(left.kind, SegmentKind::kStraight);
  const PushCommand right = policy.step(0.2, robot, box_ahead(robot, -0.3));
  EXPECT_NEAR(right.w_radps, -options.k_contact * 0.3, 1e-9);

  const PushCommand slipping = policy.step(0.3, robot, box_ahead(robot, -0.8));
  EXPECT_EQ(slipping.kind, SegmentKind::kReacquire);
  EXPECT_EQ(slipping.v_mps, options.reacquire_v_mps);
  EXPECT_LT(slipping.w_radps, -0.5);
  EXPECT_GE(slipping.w_radps, -options.w_max_radps);
}

TEST(PushPolicy, GoalSegmentsSteerTheHeadingBackTowardTheGoal) {
  PushPolicyOptions options;
  options.p_goal = 1.0;
  options.p_straight = 0.0;
  options.goal_angle_max_rad = 0.0;  // the goal lies straight ahead of the robot's heading at the segment start
  options.segment_min_s = options.segment_max_s = 5.0;
  PushPolicy policy(options, 11);
  const RobotPlanar start{0, 0, 0};
  const PushCommand first = policy.step(0.0, start, box_ahead(start));
  EXPECT_EQ(first.kind, SegmentKind::kGoal);
  EXPECT_NEAR(first.w_radps, 0.0, 1e-9);
  // Later in the segment the robot has turned left by 0.3 rad (box still centred): it must turn right.
  const RobotPlanar turned{0.1, 0.0, 0.3};
  const PushCommand back = policy.step(1.0, turned, box_ahead(turned));
  EXPECT_LT(back.w_radps, -0.25);
  const RobotPlanar turned_right{0.1, 0.0, -0.3};
  EXPECT_GT(policy.step(1.1, turned_right, box_ahead(turned_right)).w_radps, 0.25);
}

TEST(PushPolicy, SegmentKindsFollowTheirProbabilities) {
  PushPolicyOptions options;
  options.segment_min_s = options.segment_max_s = 0.1;  // a new segment at every step
  PushPolicy policy(options, 5);
  std::map<SegmentKind, int> counts;
  const RobotPlanar robot{0, 0, 0};
  const int n = 4000;
  for (int k = 0; k < n; ++k) ++counts[policy.step(0.1 * k, robot, box_ahead(robot)).kind];
  EXPECT_NEAR(counts[SegmentKind::kGoal] / double(n), options.p_goal, 0.03);
  EXPECT_NEAR(counts[SegmentKind::kStraight] / double(n), options.p_straight, 0.03);
  EXPECT_NEAR(counts[SegmentKind::kExplore] / double(n), 1.0 - options.p_goal - options.p_straight, 0.03);
  EXPECT_EQ(counts[SegmentKind::kReacquire], 0);
}

TEST(PushPolicy, BearingAndAngleWrapping) {
  EXPECT_NEAR(PushPolicy::box_bearing_rad({0, 0, M_PI / 2}, {0, 1, 0}), 0.0, 1e-12);
  EXPECT_NEAR(PushPolicy::box_bearing_rad({0, 0, 0}, {0, 1, 0}), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-M_PI), M_PI, 1e-12);
}
