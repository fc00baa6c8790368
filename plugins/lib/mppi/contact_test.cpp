#include "mppi/contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::mppi {
namespace {

// The default geometry: bumper 0.495 m ahead, 0.67 m wide; box 0.49 x 0.33 m. A box pushed on its long face sits
// with its y_O axis along the robot's heading (relative yaw -pi/2), so its centre is 0.165 m beyond the bumper.
constexpr float kLongFace = -static_cast<float>(M_PI) / 2;

TEST(BumperGap, IsZeroForABoxFlatOnTheBumperAndGrowsAsItMovesAway) {
  const ContactGeometry g;
  EXPECT_NEAR(bumper_gap_m(g, 0.66f, 0.0f, kLongFace), 0.0f, 1e-5f);
  EXPECT_NEAR(bumper_gap_m(g, 0.70f, 0.0f, kLongFace), 0.04f, 1e-5f);
  EXPECT_NEAR(bumper_gap_m(g, 0.70f, 0.2f, kLongFace), 0.04f, 1e-5f);  // still in front of the bumper
  // Pushed on the short face the box reaches 0.245 m back.
  EXPECT_NEAR(bumper_gap_m(g, 0.76f, 0.0f, 0.0f), 0.02f, 1e-5f);
}

TEST(BumperGap, IsNegativeForABoxPressedIntoTheBumper) {
  EXPECT_NEAR(bumper_gap_m(ContactGeometry(), 0.65f, 0.0f, kLongFace), -0.01f, 1e-5f);
}

TEST(BumperGap, MeasuresFromTheBumperCornerForABoxBesideIt) {
  const ContactGeometry g;
  // Box centre 0.7 m to the left: its near edge (y = 0.455) is 0.12 m beyond the bumper's corner (y = 0.335),
  // level with it along x.
  EXPECT_NEAR(bumper_gap_m(g, 0.60f, 0.70f, kLongFace), 0.12f, 1e-4f);
}

TEST(BumperGap, ARotatedBoxTouchesWithItsCorner) {
  const ContactGeometry g;
  const float yaw = kLongFace + 0.5f;
  // The corner nearest the robot lies hx |sin 0.5| + hy |cos 0.5| behind the centre.
  const float reach = 0.245f * std::sin(0.5f) + 0.165f * std::cos(0.5f);
  EXPECT_NEAR(bumper_gap_m(g, 0.495f + reach + 0.03f, 0.0f, yaw), 0.03f, 1e-4f);
}

TEST(MeasureContact, GivesTheBoxAndTheGoalInTheRobotFrame) {
  const ContactGeometry g;
  // The robot at (1, 2) facing +y in W, so that its left is -x in W; the box flat on the bumper (0.66 m ahead on
  // its long face), 0.05 m to the left.
  const Eigen::Vector3f robot_W(1.0f, 2.0f, static_cast<float>(M_PI) / 2);
  const Eigen::Vector3f box_W(0.95f, 2.66f, robot_W.z() + kLongFace);
  const Eigen::Vector2f goal_W(1.0f, 5.66f);
  const ContactMeasurement m = measure_contact(g, robot_W, box_W, goal_W);
  EXPECT_NEAR(m.forward_m, 0.66f, 1e-5f);
  EXPECT_NEAR(m.lateral_m, 0.05f, 1e-5f);
  EXPECT_NEAR(m.relative_yaw_rad, kLongFace, 1e-6f);
  EXPECT_NEAR(m.gap_m, 0.0f, 1e-5f);
  EXPECT_NEAR(m.goal_distance_m, std::hypot(0.05f, 3.0f), 1e-5f);
  // The goal lies 3 m ahead and 0.05 m to the right of the box.
  EXPECT_NEAR(m.goal_from_box_R.x(), 3.0f, 1e-5f);
  EXPECT_NEAR(m.goal_from_box_R.y(), -0.05f, 1e-5f);
}

TEST(MeasureContact, MatchesBumperGapForABoxThatLeftTheBumper) {
  const ContactGeometry g;
  const Eigen::Vector3f robot_W(0.0f, 0.0f, 0.3f), box_W(0.8f, 0.4f, 0.9f);
  const ContactMeasurement m = measure_contact(g, robot_W, box_W, Eigen::Vector2f(5.0f, 0.0f));
  EXPECT_NEAR(m.relative_yaw_rad, 0.6f, 1e-6f);
  EXPECT_EQ(m.gap_m, bumper_gap_m(g, m.forward_m, m.lateral_m, m.relative_yaw_rad));
  EXPECT_GT(m.gap_m, 0.0f);
  EXPECT_NEAR(std::hypot(m.forward_m, m.lateral_m), std::hypot(0.8f, 0.4f), 1e-5f);  // a rotation keeps lengths
}

ContactSupervisorOptions options_for_test() {
  ContactSupervisorOptions o;
  o.separation_gap_m = 0.03f;
  o.rejoin_gap_m = 0.005f;
  o.finish_radius_m = 0.9f;
  o.stall_s = 1.5f;
  o.stall_progress_m = 0.02f;
  o.recovery_max_s = 1.5f;
  o.touch_gap_m = 0.01f;
  o.separation_s = 0.5f;
  o.approach_radius_m = 2.0f;
  o.approach_speed_mps = 0.3f;
  o.approach_gain = 1.0f;
  o.approach_w_radps = 0.3f;
  return o;
}

// Feeds n states 0.1 s apart with one gap and goal distance; true when the supervisor answered kPush to all.
bool pushes_throughout(ContactSupervisor& s, int n, float gap_m, float goal_distance_m) {
  for (int i = 0; i < n; ++i) {
    if (s.update(0.1 * i, gap_m, goal_distance_m) != PushMode::kPush) return false;
  }
  return true;
}

TEST(ContactSupervisor, PushesWhileTheBumperTouchesTheBox) {
  ContactSupervisor s(options_for_test());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(s.update(0.1 * i, 0.0f, 4.0f - 0.05f * i), PushMode::kPush) << i;
}

TEST(ContactSupervisor, RecoversFromAGapFarFromTheGoalUntilTheGapCloses) {
  ContactSupervisor s(options_for_test());
  EXPECT_EQ(s.update(0.0, 0.0f, 2.0f), PushMode::kPush);
  EXPECT_EQ(s.update(0.1, 0.02f, 2.0f), PushMode::kPush);  // below separation_gap_m
  EXPECT_EQ(s.update(0.2, 0.05f, 2.0f), PushMode::kRecover);
  EXPECT_STREQ(s.reason(), "a gap opened at the bumper");
  EXPECT_EQ(s.update(0.3, 0.02f, 2.0f), PushMode::kRecover);  // closing, not closed
  EXPECT_EQ(s.update(0.4, 0.004f, 2.0f), PushMode::kPush);
}

TEST(ContactSupervisor, ARecoveryThatCannotCloseTheGapHandsBackToMppi) {
  ContactSupervisor s(options_for_test());
  EXPECT_EQ(s.update(0.0, 0.1f, 2.0f), PushMode::kRecover);
  EXPECT_EQ(s.update(1.4, 0.1f, 2.0f), PushMode::kRecover);
  EXPECT_EQ(s.update(1.5, 0.1f, 2.0f), PushMode::kPush);
}

TEST(ContactSupervisor, AGapInsideTheFinishRadiusEndsThePushForGood) {
  ContactSupervisor s(options_for_test());
  EXPECT_EQ(s.update(0.0, 0.0f, 0.95f), PushMode::kPush);
  EXPECT_EQ(s.update(0.1, 0.04f, 0.85f), PushMode::kFinish);
  EXPECT_EQ(s.update(0.2, 0.0f, 0.85f), PushMode::kFinish);  // terminal
  s.reset();
  EXPECT_EQ(s.update(0.3, 0.0f, 0.85f), PushMode::kPush);
}

TEST(ContactSupervisor, AStallInsideTheFinishRadiusEndsThePush) {
  ContactSupervisor s(options_for_test());
  // Progress at 1 cm per 0.1 s until 0.5 m, then the box stands still.
  double t = 0;
  for (float d = 0.8f; d > 0.5f; d -= 0.01f, t += 0.1) ASSERT_EQ(s.update(t, 0.0f, d), PushMode::kPush) << d;
  const double still_from = t;
  PushMode mode = PushMode::kPush;
  for (; mode == PushMode::kPush && t < still_from + 5; t += 0.1) mode = s.update(t, 0.0f, 0.5f);
  EXPECT_EQ(mode, PushMode::kFinish);
  EXPECT_NEAR(t - still_from, 1.5, 0.25);
  EXPECT_STREQ(s.reason(), "no progress towards the goal inside the finish radius");
}

TEST(ContactSupervisor, NoStallOrFinishBeyondTheApproachRadius) {
  ContactSupervisor s(options_for_test());
  EXPECT_TRUE(pushes_throughout(s, 100, 0.0f, 2.5f));
}

// Below separation_gap_m but off the box (wider than touch_gap_m): a recovery after separation_s, before the world's
// 1 s without contact runs out.
TEST(ContactSupervisor, ANarrowGapThatLastsSeparationSStartsARecovery) {
  ContactSupervisor s(options_for_test());
  double t = 0;
  for (; t < 0.45; t += 0.1) ASSERT_EQ(s.update(t, 0.015f, 3.0f), PushMode::kPush) << t;
  EXPECT_EQ(s.update(t, 0.015f, 3.0f), PushMode::kRecover);
  EXPECT_STREQ(s.reason(), "the bumper has been off the box for separation_s");
  EXPECT_EQ(s.update(t + 0.1, 0.004f, 3.0f), PushMode::kPush);
  // Touching in between restarts the clock.
  ContactSupervisor touching(options_for_test());
  for (int i = 0; i < 30; ++i) ASSERT_EQ(touching.update(0.1 * i, i % 4 == 0 ? 0.0f : 0.015f, 3.0f), PushMode::kPush);
  ContactSupervisorOptions off = options_for_test();
  off.separation_s = 0;
  ContactSupervisor never(off);
  EXPECT_TRUE(pushes_throughout(never, 30, 0.015f, 3.0f));
}

TEST(ContactSupervisor, AStallOutsideTheFinishRadiusStartsTheApproachUntilTheBoxIsInside) {
  ContactSupervisor s(options_for_test());
  double t = 0;
  PushMode mode = PushMode::kPush;
  for (; mode == PushMode::kPush && t < 5; t += 0.1) mode = s.update(t, 0.0f, 1.3f);
  EXPECT_EQ(mode, PushMode::kApproach);
  EXPECT_NEAR(t, 1.6, 0.15);  // stall_s after the first state, plus the step that saw it
  EXPECT_STREQ(s.reason(), "no progress towards the goal outside the finish radius");
  // A gap during the approach is recovered, and the approach goes on; MPPI does not come back.
  EXPECT_EQ(s.update(t, 0.05f, 1.2f), PushMode::kRecover);
  EXPECT_EQ(s.update(t + 0.1, 0.0f, 1.1f), PushMode::kApproach);
  EXPECT_EQ(s.update(t + 0.2, 0.0f, 1.0f), PushMode::kApproach);
  EXPECT_EQ(s.update(t + 0.3, 0.0f, 0.89f), PushMode::kFinish);
  EXPECT_STREQ(s.reason(), "the approach brought the box inside the finish radius");
  s.reset();
  EXPECT_EQ(s.update(10.0, 0.0f, 1.3f), PushMode::kPush);
}

TEST(ContactSupervisor, ApproachRadiusZeroNeverApproaches) {
  ContactSupervisorOptions o = options_for_test();
  o.approach_radius_m = 0;
  ContactSupervisor s(o);
  EXPECT_TRUE(pushes_throughout(s, 100, 0.0f, 1.2f));
}

TEST(ContactSupervisor, TheApproachPushesOnAndTurnsTowardsTheGoal) {
  ContactSupervisor s(options_for_test());
  const Eigen::Vector2f straight = s.approach_command({2.0f, 0.0f});
  EXPECT_FLOAT_EQ(straight(0), 0.3f);
  EXPECT_FLOAT_EQ(straight(1), 0.0f);
  const Eigen::Vector2f slightly_left = s.approach_command({2.0f, 0.2f});
  EXPECT_NEAR(slightly_left(1), std::atan2(0.2f, 2.0f), 1e-6f);
  EXPECT_FLOAT_EQ(s.approach_command({0.5f, -1.0f})(1), -0.3f);  // clamped to approach_w_radps
  EXPECT_FLOAT_EQ(s.approach_command({0.5f, -1.0f})(0), 0.3f);
}

TEST(ContactSupervisor, FinishRadiusZeroNeverFinishes) {
  ContactSupervisorOptions o = options_for_test();
  o.finish_radius_m = 0;
  o.approach_radius_m = 0;
  ContactSupervisor s(o);
  EXPECT_TRUE(pushes_throughout(s, 40, 0.0f, 0.3f));
  EXPECT_EQ(s.update(5.0, 0.1f, 0.3f), PushMode::kRecover);
}

TEST(ContactSupervisor, RecoveryDrivesTowardsTheBoxAndTurnsToItsSide) {
  ContactSupervisor s(options_for_test());
  const Eigen::Vector2f ahead = s.recovery_command(0.7f, 0.0f, 1.0f);
  EXPECT_NEAR(ahead(0), 0.3f, 1e-6f);
  EXPECT_NEAR(ahead(1), 0.0f, 1e-6f);
  const Eigen::Vector2f right = s.recovery_command(0.7f, -0.3f, 1.0f);
  EXPECT_GT(right(0), 0.0f);
  EXPECT_LT(right(0), 0.3f);
  EXPECT_LT(right(1), 0.0f);
  EXPECT_GE(right(1), -1.0f);
  EXPECT_NEAR(s.recovery_command(0.0f, 0.7f, 0.4f)(1), 0.4f, 1e-6f);  // clamped
}

}  // namespace
}  // namespace pushflow::mppi
