// ros_cmd_vel_publisher against a real rosmaster: the graph's commands arrive as geometry_msgs/Twist, and the
// graph's end sends a stop.
#include "ros_cmd_vel_publisher_node.h"

#include <pushflow/testing/fake_process_context.h>
#include <ros_bridge/testing/rosmaster.h>

#include <geometry_msgs/Twist.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <gtest/gtest.h>

namespace pushflow::ros_cmd_vel_publisher {
namespace {

using ros_bridge::RosSession;
using ros_bridge::testing::RosmasterEnvironment;
using ros_bridge::testing::send_until;
using ros_bridge::testing::spin_until;
using testing::FakeProcessContext;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

TEST(RosCmdVelPublisher, TheGraphsCommandsArriveAsTwistsAndItsEndAsAStop) {
  RosCmdVelPublisherNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("topic", std::string("/husky/cmd_vel"));
  ASSERT_TRUE(node.open(ctx).ok()) << ctx.log_text();
  std::shared_ptr<RosSession> session;
  ASSERT_TRUE(RosSession::acquire({}, &session).ok());
  ros::CallbackQueue queue;
  std::vector<geometry_msgs::Twist> got;
  ros::SubscribeOptions ops;
  ops.init<geometry_msgs::Twist>("/husky/cmd_vel", 10,
                                 [&](const geometry_msgs::Twist::ConstPtr& t) { got.push_back(*t); });
  ops.callback_queue = &queue;
  ros::Subscriber sub = session->handle().subscribe(ops);
  ASSERT_TRUE(spin_until([&] { return sub.getNumPublishers() > 0; }));
  msg::Control c;
  c.set_v(0.35);
  c.set_w(-0.25);
  ctx.set_input("cmd_vel", c, 1'000'000);
  int sent = 0;
  ASSERT_TRUE(send_until([&] { sent += node.process(ctx).ok(); }, [&] { return got.size() >= 1; },
                         [&] { queue.callAvailable(); }));
  EXPECT_DOUBLE_EQ(got[0].linear.x, 0.35);
  EXPECT_DOUBLE_EQ(got[0].angular.z, -0.25);
  EXPECT_DOUBLE_EQ(got[0].linear.y, 0.0);
  ASSERT_TRUE(node.close(ctx).ok());
  ASSERT_TRUE(spin_until([&] { return got.size() >= 2; }, [&] { queue.callAvailable(); }));
  EXPECT_DOUBLE_EQ(got[1].linear.x, 0.0) << "stop_on_close";
  EXPECT_DOUBLE_EQ(got[1].angular.z, 0.0);
  EXPECT_EQ(ctx.metrics().at("cmd_vel_published"), static_cast<double>(sent + 1)) << "the commands and the stop";
}

TEST(RosCmdVelPublisher, ANonFiniteCommandIsAnErrorAndNotSent) {
  RosCmdVelPublisherNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("topic", std::string("/nan/cmd_vel"));
  ASSERT_TRUE(node.open(ctx).ok());
  msg::Control c;
  c.set_v(std::nan(""));
  ctx.set_input("cmd_vel", c, 0);
  const Status status = node.process(ctx);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("non-finite"), std::string::npos) << status.message();
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("cmd_vel_published"), 1.0) << "only the stop";
}

TEST(RosCmdVelPublisher, NoMasterIsAnErrorAtOpen) {
  RosCmdVelPublisherNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("master_uri", "http://127.0.0.1:" + std::to_string(ros_bridge::testing::free_local_port()));
  ctx.set_param("master_timeout_s", 0.2);
  const Status status = node.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no ROS master answers"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace pushflow::ros_cmd_vel_publisher
