// ros_odometry_source against a real rosmaster (started on a free port for this binary): a Husky's wheel odometry
// and gyro arrive as the planar Odometry and the Imu that odometry_ekf fuses, with the graph's frames, their stamps
// mapped to graph time and their covariances picked out of ROS's; bad messages are rejected, counted and named; a
// silent IMU topic is warned about and stops the run naming it while the odometry keeps coming.
#include "ros_odometry_source_node.h"

#include <ros_bridge/testing/ticked_source.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

namespace pushflow::ros_odometry_source {
namespace {

using ros_bridge::RosSession;
using ros_bridge::testing::ros_time;
using ros_bridge::testing::RosmasterEnvironment;
using testing::FakeProcessContext;
using Source = ros_bridge::testing::TickedSource<RosOdometrySourceNode>;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

std::function<void(FakeProcessContext&)> params(const std::string& odometry_topic, const std::string& imu_topic) {
  return [=](FakeProcessContext& c) {
    c.set_param("odometry_topic", odometry_topic);
    c.set_param("imu_topic", imu_topic);
  };
}

// As husky_control's diff_drive_controller publishes it: diagonal covariances, 1e6 on the axes it does not measure.
nav_msgs::Odometry make_odometry(int64_t stamp_ns, double x, double yaw, double v, double w) {
  nav_msgs::Odometry o;
  o.header.stamp = ros_time(stamp_ns);
  o.header.frame_id = "odom";
  o.child_frame_id = "base_link";
  o.pose.pose.position.x = x;
  o.pose.pose.position.y = 0.5 * x;
  o.pose.pose.orientation.w = std::cos(yaw / 2);
  o.pose.pose.orientation.z = std::sin(yaw / 2);
  o.twist.twist.linear.x = v;
  o.twist.twist.angular.z = w;
  const double diagonal[6] = {0.001, 0.001, 1e6, 1e6, 1e6, 1000};
  for (int i = 0; i < 6; ++i) o.pose.covariance[7 * i] = o.twist.covariance[7 * i] = diagonal[i];
  return o;
}

sensor_msgs::Imu make_imu(int64_t stamp_ns, double rate) {
  sensor_msgs::Imu m;
  m.header.stamp = ros_time(stamp_ns);
  m.header.frame_id = "imu_link";
  m.angular_velocity.z = rate;
  m.angular_velocity_covariance = {4e-6, 0, 0, 0, 4e-6, 0, 0, 0, 4e-6};
  m.orientation_covariance[0] = -1;
  return m;
}

TEST(RosOdometrySource, IsASourceWithOdometryAndImuOutputsAndTheOdometryTopicRequired) {
  RosOdometrySourceNode node;
  const NodeContract& c = node.contract();
  EXPECT_TRUE(c.is_source);
  EXPECT_TRUE(c.inputs.empty());
  ASSERT_EQ(c.outputs.size(), 2u);
  EXPECT_EQ(c.find_output("odometry")->type.name, "pushflow.msg.Odometry");
  EXPECT_EQ(c.find_output("imu")->type.name, "pushflow.msg.Imu");
  EXPECT_TRUE(c.find_param("odometry_topic")->required);
  EXPECT_FALSE(c.find_param("imu_topic")->required);
  EXPECT_NE(c.find_param("silence_timeout_s"), nullptr) << "the ros_bridge source's parameters";
}

TEST(RosOdometrySource, AHuskysOdometryAndGyroArriveInTheGraphsFramesWithTheirStampsAndCovariances) {
  Source s(params("/husky_velocity_controller/odom", "/imu/data"));
  ASSERT_TRUE(s.open().ok()) << s.ctx().log_text();
  ros::Publisher odometry = s.advertise_connected<nav_msgs::Odometry>("/husky_velocity_controller/odom");
  ros::Publisher imu = s.advertise_connected<sensor_msgs::Imu>("/imu/data");
  const int64_t t0 = s.graph_start() + 40'000'000;
  for (int k = 0; k < 5; ++k) odometry.publish(make_odometry(t0 + k * 20'000'000, 0.01 * k, 0.2, 0.5, -0.1));
  for (int k = 0; k < 10; ++k) imu.publish(make_imu(t0 + k * 10'000'000 + 1'000'000, -0.12));
  ASSERT_TRUE(s.wait_outputs<msg::Odometry>("odometry", 5));
  ASSERT_TRUE(s.wait_outputs<msg::Imu>("imu", 10));
  const auto out = s.ctx().outputs<msg::Odometry>("odometry");
  ASSERT_EQ(out.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(out[k].first, t0 + k * 20'000'000 - s.graph_start());
    const msg::Odometry& o = *out[k].second;
    EXPECT_EQ(o.header().stamp_ns(), out[k].first);
    EXPECT_EQ(o.header().frame_id(), "odom");
    EXPECT_EQ(o.child_frame_id(), "R");
    EXPECT_NEAR(o.x(), 0.01 * k, 1e-12);
    EXPECT_NEAR(o.y(), 0.005 * k, 1e-12);
    EXPECT_NEAR(o.theta(), 0.2, 1e-12);
    EXPECT_EQ(o.v(), 0.5);
    EXPECT_EQ(o.w(), -0.1);
    EXPECT_EQ(std::vector<double>(o.pose_covariance().begin(), o.pose_covariance().end()),
              (std::vector<double>{0.001, 0, 0, 0, 0.001, 0, 0, 0, 1000}));
    EXPECT_EQ(std::vector<double>(o.twist_covariance().begin(), o.twist_covariance().end()),
              (std::vector<double>{0.001, 0, 0, 1000}));
  }
  const auto rates = s.ctx().outputs<msg::Imu>("imu");
  ASSERT_EQ(rates.size(), 10u);
  EXPECT_EQ(rates[3].first, t0 + 31'000'000 - s.graph_start());
  EXPECT_EQ(rates[3].second->header().frame_id(), "R");
  EXPECT_EQ(rates[3].second->angular_velocity().z(), -0.12);
  EXPECT_EQ(rates[3].second->angular_velocity_variance(), 4e-6);
  ASSERT_TRUE(s.close().ok());
  EXPECT_EQ(s.ctx().metrics().at("odometry_received"), 5.0);
  EXPECT_EQ(s.ctx().metrics().at("imu_received"), 10.0);
  EXPECT_EQ(s.ctx().metrics().at("odometry_rejected"), 0.0);
}

TEST(RosOdometrySource, WithoutAnImuTopicOnlyTheOdometryIsReadAndEmptyFramesKeepTheMessages) {
  Source s(params("/odometry/filtered", ""));
  s.ctx().set_param("frame_id", std::string());
  s.ctx().set_param("child_frame_id", std::string());
  ASSERT_TRUE(s.open().ok()) << s.ctx().log_text();
  ros::Publisher odometry = s.advertise_connected<nav_msgs::Odometry>("/odometry/filtered");
  odometry.publish(make_odometry(s.graph_start() + 10'000'000, 1, 0, 0.2, 0));
  ASSERT_TRUE(s.wait_outputs<msg::Odometry>("odometry", 1));
  const auto out = s.ctx().outputs<msg::Odometry>("odometry");
  EXPECT_EQ(out[0].second->header().frame_id(), "odom");
  EXPECT_EQ(out[0].second->child_frame_id(), "base_link");
  EXPECT_TRUE(s.ctx().outputs<msg::Imu>("imu").empty());
  EXPECT_EQ(s.ctx().log_text().find("sensor_msgs/Imu"), std::string::npos) << "no IMU subscribed: "
                                                                           << s.ctx().log_text();
  ASSERT_TRUE(s.close().ok());
  EXPECT_EQ(s.ctx().metrics().count("imu_received"), 0u);
}

TEST(RosOdometrySource, BadMessagesAreRejectedCountedAndNamed) {
  Source s(params("/bad/odom", "/bad/imu"));
  ASSERT_TRUE(s.open().ok());
  ros::Publisher odometry = s.advertise_connected<nav_msgs::Odometry>("/bad/odom");
  ros::Publisher imu = s.advertise_connected<sensor_msgs::Imu>("/bad/imu");
  const int64_t t0 = s.graph_start() + 10'000'000;
  nav_msgs::Odometry nan_twist = make_odometry(t0, 0, 0, 0, 0);
  nan_twist.twist.twist.angular.z = std::nan("");
  odometry.publish(nan_twist);
  nav_msgs::Odometry negative = make_odometry(t0 + 1'000'000, 0, 0, 0, 0);
  negative.twist.covariance[0] = -0.5;
  odometry.publish(negative);
  odometry.publish(make_odometry(0, 0, 0, 0, 0));  // stamp never set
  sensor_msgs::Imu no_rate = make_imu(t0, 0.1);
  no_rate.angular_velocity_covariance[0] = -1;
  imu.publish(no_rate);
  odometry.publish(make_odometry(t0 + 5'000'000, 2, 0, 0.1, 0));  // a good one after them
  ASSERT_TRUE(s.wait_outputs<msg::Odometry>("odometry", 1));
  ASSERT_TRUE(ros_bridge::testing::spin_until(
      [&] { return s.ctx().log_text().find("/bad/imu rejected") != std::string::npos; }, [&] { s.tick(); }));
  const std::string log = s.ctx().log_text();
  EXPECT_NE(log.find("odometry: a message on /bad/odom rejected, /bad/odom: twist has a non-finite value"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("odometry: a message on /bad/odom rejected, stamped 0 ns"), std::string::npos) << log;
  EXPECT_NE(log.find("imu: a message on /bad/imu rejected, /bad/imu: the IMU message has no angular velocity"),
            std::string::npos)
      << log;
  const auto out = s.ctx().outputs<msg::Odometry>("odometry");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].second->x(), 2.0);
  EXPECT_TRUE(s.ctx().outputs<msg::Imu>("imu").empty());
  ASSERT_TRUE(s.close().ok());
  EXPECT_EQ(s.ctx().metrics().at("odometry_rejected"), 3.0) << "the negative variance too, logged under the first";
  EXPECT_EQ(s.ctx().metrics().at("imu_rejected"), 1.0);
}

TEST(RosOdometrySource, ATwistOnTheImuTopicIsRejectedAndOneAdvertisedWithAnotherTypeIsAnErrorAtOpen) {
  Source s(params("/typed/odom", "/typed/imu"));
  ASSERT_TRUE(s.open().ok());
  ros::Publisher twist = s.advertise_connected<geometry_msgs::Twist>("/typed/imu");
  twist.publish(geometry_msgs::Twist());
  ASSERT_TRUE(ros_bridge::testing::spin_until(
      [&] { return s.ctx().log_text().find("rejected") != std::string::npos; }, [&] { s.tick(); }));
  EXPECT_NE(s.ctx().log_text().find("imu: a message on /typed/imu rejected, it is a geometry_msgs/Twist, not a "
                                    "sensor_msgs/Imu"),
            std::string::npos)
      << s.ctx().log_text();

  RosOdometrySourceNode node;
  FakeProcessContext ctx(node);
  params("/typed/odom_again", "/typed/imu")(ctx);  // /typed/imu is advertised as a Twist by now
  const Status status = node.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("imu: topic /typed/imu is advertised as geometry_msgs/Twist, not sensor_msgs/Imu"),
            std::string::npos)
      << status.message();
}

// The odometry keeps coming and the IMU topic never does: the warnings and then the error name the IMU topic only
// (graph time; the fake clock moves 2 ms a tick).
TEST(RosOdometrySource, ASilentImuTopicIsWarnedAboutThenStopsTheRunWhileTheOdometryComes) {
  RosOdometrySourceNode node;
  FakeProcessContext ctx(node);
  params("/silent/odom", "/silent/imu")(ctx);
  ctx.set_param("silence_warn_s", 0.1);
  ctx.set_param("silence_timeout_s", 0.4);
  ASSERT_TRUE(node.open(ctx).ok()) << ctx.log_text();
  std::shared_ptr<RosSession> session;
  ASSERT_TRUE(RosSession::acquire({}, &session).ok());
  ros::Publisher out = session->handle().advertise<nav_msgs::Odometry>("/silent/odom", 50);
  ASSERT_TRUE(ros_bridge::testing::spin_until([&] { return out.getNumSubscribers() > 0; }));
  int64_t t = 0;
  Status status;
  int sent = 0;
  while (status.ok() && t < 1'000'000'000) {
    if (t > 0 && t % 10'000'000 == 0)  // one odometry message every 10 ms of graph time
      out.publish(make_odometry(*session->graph_start_ros_ns() + t, 0, 0, 0, 0)), ++sent;
    status = ctx.run_source(node, t);
    t += 2'000'000;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_FALSE(status.ok()) << "no error after 1 s without an IMU message";
  EXPECT_NE(status.message().find("topic /silent/imu (sensor_msgs/Imu) sent nothing for 0.4 s since the graph "
                                  "started (nothing received yet)"),
            std::string::npos)
      << status.message();
  EXPECT_LE(t, 450'000'000) << "the error comes at silence_timeout_s";
  EXPECT_GT(ctx.outputs<msg::Odometry>("odometry").size(), 10u) << "the odometry came all along";
  EXPECT_EQ(ctx.log_text().find("topic /silent/odom (nav_msgs/Odometry) has sent nothing"), std::string::npos)
      << ctx.log_text();
  EXPECT_NE(ctx.log_text().find("topic /silent/imu (sensor_msgs/Imu) has sent nothing for"), std::string::npos)
      << ctx.log_text();
  ASSERT_TRUE(ctx.stop_reason().has_value());
  EXPECT_NE(ctx.stop_reason()->find("/silent/imu"), std::string::npos);
  ASSERT_TRUE(node.close(ctx).ok());
}

TEST(RosOdometrySource, AnEmptyOdometryTopicIsAnErrorAtOpen) {
  RosOdometrySourceNode node;
  FakeProcessContext ctx(node);
  params("", "/imu/data")(ctx);
  const Status status = node.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("odometry_topic: empty"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace pushflow::ros_odometry_source
