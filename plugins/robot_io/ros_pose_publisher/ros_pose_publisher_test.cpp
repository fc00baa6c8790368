// ros_pose_publisher against a real rosmaster: a graph pose arrives as PoseStamped, Odometry or TF, with its frames
// and its stamp mapped to ROS time.
#include "ros_pose_publisher_node.h"

#include <pushflow/testing/fake_process_context.h>
#include <ros_bridge/testing/rosmaster.h>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>

#include <gtest/gtest.h>

namespace pushflow::ros_pose_publisher {
namespace {

using ros_bridge::RosSession;
using ros_bridge::testing::RosmasterEnvironment;
using ros_bridge::testing::send_until;
using ros_bridge::testing::spin_until;
using testing::FakeProcessContext;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

msg::Pose graph_pose() {
  msg::Pose p;
  p.mutable_header()->set_frame_id("W");
  p.set_child_frame_id("O");
  p.mutable_position()->set_x(1.5);
  p.mutable_position()->set_y(-2.0);
  p.mutable_position()->set_z(0.18);
  p.mutable_orientation()->set_w(std::cos(0.2));
  p.mutable_orientation()->set_z(std::sin(0.2));
  return p;
}

int64_t ns_of(const ros::Time& t) { return static_cast<int64_t>(t.sec) * 1'000'000'000 + t.nsec; }

// Publishes one pose through the node as `message` and returns what a subscriber of type M got.
template <class M>
M round_trip(const std::string& message, const std::string& topic, int64_t* graph_start_ns) {
  RosPosePublisherNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("topic", topic);
  ctx.set_param("message", message);
  EXPECT_TRUE(node.open(ctx).ok()) << ctx.log_text();
  std::shared_ptr<RosSession> session;
  EXPECT_TRUE(RosSession::acquire({}, &session).ok());
  ros::CallbackQueue queue;
  std::vector<M> got;
  ros::SubscribeOptions ops;
  ops.init<M>(topic, 10, [&](const boost::shared_ptr<const M>& m) { got.push_back(*m); });
  ops.callback_queue = &queue;
  ros::Subscriber sub = session->handle().subscribe(ops);
  EXPECT_TRUE(spin_until([&] { return sub.getNumPublishers() > 0; }));
  ctx.set_stamp_ns(250'000'000);
  ctx.set_input("pose", graph_pose(), 250'000'000);
  EXPECT_TRUE(send_until([&] { EXPECT_TRUE(node.process(ctx).ok()); }, [&] { return !got.empty(); },
                         [&] { queue.callAvailable(); }));
  *graph_start_ns = *session->graph_start_ros_ns();
  EXPECT_TRUE(node.close(ctx).ok());
  return got.empty() ? M() : got[0];
}

TEST(RosPosePublisher, PoseStampedCarriesThePoseAndTheStampInRosTime) {
  int64_t start = 0;
  const auto p = round_trip<geometry_msgs::PoseStamped>("pose_stamped", "/out/pose", &start);
  EXPECT_EQ(ns_of(p.header.stamp), start + 250'000'000);
  EXPECT_EQ(p.header.frame_id, "W");
  EXPECT_DOUBLE_EQ(p.pose.position.x, 1.5);
  EXPECT_DOUBLE_EQ(p.pose.position.y, -2.0);
  EXPECT_DOUBLE_EQ(p.pose.orientation.z, std::sin(0.2));
}

TEST(RosPosePublisher, OdometryAndTfCarryTheChildFrame) {
  int64_t start = 0;
  const auto o = round_trip<nav_msgs::Odometry>("odometry", "/out/odom", &start);
  EXPECT_EQ(ns_of(o.header.stamp), start + 250'000'000);
  EXPECT_EQ(o.child_frame_id, "O");
  EXPECT_DOUBLE_EQ(o.pose.pose.position.z, 0.18);
  const auto tf = round_trip<tf2_msgs::TFMessage>("tf", "/out/tf", &start);
  ASSERT_EQ(tf.transforms.size(), 1u);
  EXPECT_EQ(tf.transforms[0].header.frame_id, "W");
  EXPECT_EQ(tf.transforms[0].child_frame_id, "O");
  EXPECT_DOUBLE_EQ(tf.transforms[0].transform.translation.x, 1.5);
  EXPECT_EQ(ns_of(tf.transforms[0].header.stamp), start + 250'000'000);
}

TEST(RosPosePublisher, APoseThatIsNotARotationIsAnError) {
  RosPosePublisherNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("topic", std::string("/out/bad"));
  ASSERT_TRUE(node.open(ctx).ok());
  msg::Pose p = graph_pose();
  p.mutable_orientation()->set_w(2.0);
  ctx.set_input("pose", p, 0);
  const Status status = node.process(ctx);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("is not a rotation"), std::string::npos) << status.message();
  ASSERT_TRUE(node.close(ctx).ok());
}

}  // namespace
}  // namespace pushflow::ros_pose_publisher
