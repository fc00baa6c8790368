// pose_velocity node: one robot state per pose at its stamp, with the pose's position and yaw and the velocities
// over window_s; malformed poses are errors and repeated stamps are passed over, neither moving the estimate.
#include "pose_velocity_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::pose_velocity {
namespace {

using testing::FakeProcessContext;

msg::Pose robot_pose(double x, double y, double yaw) {
  msg::Pose p;
  p.mutable_header()->set_frame_id("W");
  p.set_child_frame_id("R");
  p.mutable_position()->set_x(x);
  p.mutable_position()->set_y(y);
  p.mutable_position()->set_z(0.1);
  p.mutable_orientation()->set_w(std::cos(yaw / 2));
  p.mutable_orientation()->set_z(std::sin(yaw / 2));
  return p;
}

Status fire(PoseVelocityNode& node, FakeProcessContext& ctx, int64_t t_ns, const msg::Pose& pose) {
  ctx.set_stamp_ns(t_ns);
  ctx.set_input("robot_pose", pose, t_ns);
  return node.process(ctx);
}

TEST(PoseVelocityNode, TheRobotPoseDrivesItAndTheStateIsItsOutput) {
  PoseVelocityNode node;
  const NodeContract& c = node.contract();
  ASSERT_EQ(c.inputs.size(), 1u);
  EXPECT_EQ(c.find_input("robot_pose")->wiring.policy, InputPolicy::kExact);
  EXPECT_TRUE(c.find_input("robot_pose")->required);
  ASSERT_EQ(c.outputs.size(), 1u);
  EXPECT_NE(c.find_output("robot_state"), nullptr);
  EXPECT_FALSE(c.is_source);
}

TEST(PoseVelocityNode, AStraightDriveWithATurnGivesItsVAndWAtEachPosesStamp) {
  PoseVelocityNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  // 0.5 m/s along the heading (yaw 0.3 rad, held: a straight line) sampled at 100 Hz, then a turn on the spot.
  for (int k = 0; k < 10; ++k) {
    const double t = k * 0.01;
    const msg::Pose pose = robot_pose(1 + 0.5 * t * std::cos(0.3), 2 + 0.5 * t * std::sin(0.3), 0.3);
    ASSERT_TRUE(fire(node, ctx, k * 10'000'000, pose).ok());
  }
  auto states = ctx.outputs<msg::RobotState>("robot_state");
  ASSERT_EQ(states.size(), 10u);
  EXPECT_EQ(states[0].second->v(), 0.0) << "no velocity from one pose";
  for (int k = 0; k < 10; ++k) EXPECT_EQ(states[k].first, k * 10'000'000);
  const msg::RobotState& last = *states.back().second;
  EXPECT_EQ(last.header().stamp_ns(), 90'000'000);
  EXPECT_EQ(last.header().frame_id(), "W");
  EXPECT_NEAR(last.x(), 1 + 0.5 * 0.09 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(last.theta(), 0.3, 1e-12);
  EXPECT_NEAR(last.v(), 0.5, 1e-9);
  EXPECT_NEAR(last.w(), 0.0, 1e-9);
  ctx.clear_outputs();
  const double x = 1 + 0.5 * 0.09 * std::cos(0.3), y = 2 + 0.5 * 0.09 * std::sin(0.3);
  for (int k = 1; k <= 5; ++k)
    ASSERT_TRUE(fire(node, ctx, (90 + 10 * k) * 1'000'000, robot_pose(x, y, 0.3 - 0.01 * k)).ok());
  states = ctx.outputs<msg::RobotState>("robot_state");
  EXPECT_NEAR(states.back().second->w(), -1.0, 1e-9) << "-0.01 rad per 10 ms";
  EXPECT_NEAR(states.back().second->v(), 0.0, 1e-9);
}

TEST(PoseVelocityNode, TheWindowSetsTheSpanOfTheDifferences) {
  PoseVelocityNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("window_s", 0.02);
  ASSERT_TRUE(node.open(ctx).ok());
  // Still, then 1 m/s: with a 20 ms window the speed is already 1 two poses into the motion.
  for (int k = 0; k <= 10; ++k) ASSERT_TRUE(fire(node, ctx, k * 10'000'000, robot_pose(0, 0, 0)).ok());
  ASSERT_TRUE(fire(node, ctx, 110'000'000, robot_pose(0.01, 0, 0)).ok());
  ASSERT_TRUE(fire(node, ctx, 120'000'000, robot_pose(0.02, 0, 0)).ok());
  EXPECT_NEAR(ctx.last_output<msg::RobotState>("robot_state")->v(), 1.0, 1e-9);
}

TEST(PoseVelocityNode, AMalformedPoseIsAnErrorAndARepeatedStampIsPassedOver) {
  PoseVelocityNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(fire(node, ctx, 0, robot_pose(0, 0, 0)).ok());
  msg::Pose bad = robot_pose(0, 0, 0);
  bad.mutable_orientation()->set_w(2.0);
  const Status status = fire(node, ctx, 10'000'000, bad);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("robot_pose"), std::string::npos) << status.message();
  ASSERT_TRUE(fire(node, ctx, 10'000'000, robot_pose(0.01, 0, 0)).ok());
  ASSERT_TRUE(fire(node, ctx, 10'000'000, robot_pose(9, 0, 0)).ok());
  const auto states = ctx.outputs<msg::RobotState>("robot_state");
  ASSERT_EQ(states.size(), 2u) << "neither the malformed pose nor the repeated stamp gives a state";
  EXPECT_NEAR(states.back().second->v(), 1.0, 1e-9);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("repeated_stamps"), 1.0);
}

}  // namespace
}  // namespace pushflow::pose_velocity
