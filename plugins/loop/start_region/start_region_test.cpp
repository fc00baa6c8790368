// start_region node: the start region in the robot frame until the first prediction, then each prediction once at
// its own stamp; the parameters (offset, yaw in radians) and a malformed offset.

#include "start_region_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace pushflow::start_region {
namespace {

using testing::FakeProcessContext;

msg::Pose planar_pose_msg(double x, double y, double yaw, int64_t stamp_ns) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, 0.0;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose_to_msg(T, stamp_ns, "W", "R");
}

// Fires the node at stamp_ns with the robot at (x, y, yaw).
void fire(StartRegionNode& node, FakeProcessContext& ctx, double x, double y, double yaw, int64_t stamp_ns) {
  ctx.set_stamp_ns(stamp_ns);
  ctx.set_input("robot_pose", planar_pose_msg(x, y, yaw, stamp_ns), stamp_ns);
  ASSERT_TRUE(node.process(ctx).ok());
}

TEST(StartRegionNode, TheRobotDrivesItAndPredictionsAreSampled) {
  StartRegionNode node;
  const NodeContract& c = node.contract();
  ASSERT_NE(c.find_input("robot_pose"), nullptr);
  EXPECT_EQ(c.find_input("robot_pose")->wiring.policy, InputPolicy::kExact);
  ASSERT_NE(c.find_input("prediction"), nullptr);
  EXPECT_EQ(c.find_input("prediction")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_FALSE(c.find_input("prediction")->required);
  ASSERT_NE(c.find_output("object_pose"), nullptr);
}

TEST(StartRegionNode, PredictsTheBoxOnTheBumperUntilTheFirstPrediction) {
  StartRegionNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  fire(node, ctx, 1.0, 2.0, 0.3, 100);
  const auto out = ctx.outputs<msg::Pose>("object_pose");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].first, 100);
  const Eigen::Isometry3d T_W_O = pose_from_msg(*out[0].second);
  // 0.66 m ahead of the robot centre, 0.1825 m up, turned a quarter turn (the long face pushed).
  EXPECT_NEAR(T_W_O.translation().x(), 1.0 + 0.66 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(T_W_O.translation().y(), 2.0 + 0.66 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(T_W_O.translation().z(), 0.1825, 1e-12);
  EXPECT_NEAR(yaw_of(Eigen::Matrix3d(T_W_O.linear())), 0.3 + M_PI / 2, 1e-12);
  EXPECT_EQ(out[0].second->child_frame_id(), "O");
}

TEST(StartRegionNode, ThenPassesEachPredictionOnceAtItsStamp) {
  StartRegionNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  fire(node, ctx, 0.0, 0.0, 0.0, 100);
  const msg::Pose prediction = planar_pose_msg(3.0, 1.0, 0.2, 250);
  ctx.set_input("prediction", prediction, 250);
  fire(node, ctx, 0.1, 0.0, 0.0, 200);
  fire(node, ctx, 0.2, 0.0, 0.0, 300);  // the same prediction again: nothing new
  ctx.set_input("prediction", planar_pose_msg(3.5, 1.0, 0.2, 350), 350);
  fire(node, ctx, 0.3, 0.0, 0.0, 400);
  const auto out = ctx.outputs<msg::Pose>("object_pose");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].first, 250);
  EXPECT_DOUBLE_EQ(out[1].second->position().x(), 3.0);
  EXPECT_EQ(out[2].first, 350);
  EXPECT_DOUBLE_EQ(out[2].second->position().x(), 3.5);
}

TEST(StartRegionNode, TheOffsetAndTheYawInRadiansAreParameters) {
  StartRegionNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("box_in_robot_m", std::vector<double>{0.5, -0.1, 0.2});
  ctx.set_param("box_yaw_in_robot_rad", 0.0);  // the short face pushed
  ASSERT_TRUE(node.open(ctx).ok());
  fire(node, ctx, 1.0, 0.0, M_PI / 2, 0);
  const Eigen::Isometry3d T_W_O = pose_from_msg(*ctx.last_output<msg::Pose>("object_pose"));
  EXPECT_NEAR(T_W_O.translation().x(), 1.1, 1e-12);
  EXPECT_NEAR(T_W_O.translation().y(), 0.5, 1e-12);
  EXPECT_NEAR(T_W_O.translation().z(), 0.2, 1e-12);
  EXPECT_NEAR(yaw_of(Eigen::Matrix3d(T_W_O.linear())), M_PI / 2, 1e-12);
}

TEST(StartRegionNode, AnOffsetThatIsNotThreeNumbersFailsOpen) {
  StartRegionNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("box_in_robot_m", std::vector<double>{0.66, 0.0});
  const Status s = node.open(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("box_in_robot_m"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow::start_region
