// ros_subscriber against a real rosmaster (started on a free port for this binary): what a ROS publisher sends
// arrives in the graph with its content and its stamp mapped to graph time; wrong types and stale stamps are
// rejected and counted; no master is an error within the timeout.
#include "ros_subscriber_node.h"

#include <pushflow/testing/fake_process_context.h>
#include <ros_bridge/testing/rosmaster.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>

namespace pushflow::ros_subscriber {
namespace {

using ros_bridge::RosSession;
using ros_bridge::testing::RosmasterEnvironment;
using ros_bridge::testing::spin_until;
using testing::FakeProcessContext;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

constexpr int64_t kPollNs = 2'000'000;

// A node under test on its own topics (a test's name keeps them apart from other tests' publishers), ticked in
// real time: each tick() advances the fake graph clock by the poll period and lets ROS deliver.
class Subscribed {
 public:
  Subscribed(const std::string& prefix, std::function<void(FakeProcessContext&)> set = {}) : ctx_(node_) {
    ctx_.set_param("image_topic", prefix + "/image");
    ctx_.set_param("camera_info_topic", prefix + "/camera_info");
    ctx_.set_param("robot_pose_topic", prefix + "/robot");
    ctx_.set_param("object_pose_topic", prefix + "/box");
    if (set) set(ctx_);
  }
  Status open() {
    Status s = node_.open(ctx_);
    if (s.ok()) s = RosSession::acquire({}, &session_);
    if (s.ok()) tick();  // fixes the graph start
    return s;
  }
  void tick() {
    ASSERT_TRUE(ctx_.run_source(node_, t_).ok());
    t_ += kPollNs;
  }
  int64_t graph_start() const { return *session_->graph_start_ros_ns(); }
  ros::NodeHandle& nh() { return session_->handle(); }
  FakeProcessContext& ctx() { return ctx_; }
  RosSubscriberNode& node() { return node_; }
  // Ticks until `count` packets are on `port` (or 5 s).
  template <class T>
  bool wait_outputs(const std::string& port, size_t count) {
    return spin_until([&] { return ctx_.outputs<T>(port).size() >= count; }, [&] { tick(); });
  }
  ~Subscribed() { (void)node_.close(ctx_); }

 private:
  RosSubscriberNode node_;
  FakeProcessContext ctx_;
  std::shared_ptr<RosSession> session_;
  int64_t t_ = 0;
};

template <class M>
ros::Publisher advertise_connected(Subscribed& s, const std::string& topic) {
  ros::Publisher p = s.nh().advertise<M>(topic, 20);
  EXPECT_TRUE(spin_until([&] { return p.getNumSubscribers() > 0; }, [&] { s.tick(); })) << topic;
  return p;
}

ros::Time ros_time(int64_t ns) { return ros::Time(static_cast<uint32_t>(ns / 1'000'000'000),
                                                  static_cast<uint32_t>(ns % 1'000'000'000)); }

// A 3 x 2 image in `encoding`, with distinct values per pixel and channel.
sensor_msgs::Image make_image(const std::string& encoding, int channels, int bytes_per_channel) {
  sensor_msgs::Image image;
  image.encoding = encoding;
  image.width = 3;
  image.height = 2;
  image.step = image.width * channels * bytes_per_channel + 4;  // padded rows, as some drivers write
  image.data.resize(image.step * image.height);
  for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<uint8_t>(7 * i + 1);
  return image;
}

sensor_msgs::CameraInfo make_camera_info() {
  sensor_msgs::CameraInfo info;
  info.width = 3;
  info.height = 2;
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {521.5, 0, 1.25, 0, 520.5, 0.75, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {521.5, 0, 1.25, 0, 0, 520.5, 0.75, 0, 0, 0, 1, 0};
  return info;
}

TEST(RosSubscriber, ImagesOfEveryEncodingArriveWithTheirPixelsKAndStamps) {
  Subscribed s("/enc");
  ASSERT_TRUE(s.open().ok());
  ros::Publisher images = advertise_connected<sensor_msgs::Image>(s, "/enc/image");
  ros::Publisher infos = advertise_connected<sensor_msgs::CameraInfo>(s, "/enc/camera_info");
  struct Case {
    std::string encoding;
    int channels, bytes, cv_type;
  };
  const std::vector<Case> cases = {{"rgb8", 3, 1, CV_8UC3},  {"bgr8", 3, 1, CV_8UC3},   {"bgra8", 4, 1, CV_8UC3},
                                   {"mono8", 1, 1, CV_8UC1}, {"16UC1", 1, 2, CV_16UC1}, {"32FC1", 1, 4, CV_32FC1}};
  const int64_t t0 = s.graph_start() + 100'000'000;
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    sensor_msgs::Image image = make_image(c.encoding, c.channels, c.bytes);
    if (c.encoding == "32FC1") {  // finite floats
      for (size_t i = 0; i + 4 <= image.data.size(); i += 4) {
        const float v = 0.5f + static_cast<float>(i);
        std::memcpy(&image.data[i], &v, 4);
      }
    }
    image.header.stamp = ros_time(t0 + static_cast<int64_t>(k) * 10'000'000);
    sensor_msgs::CameraInfo info = make_camera_info();
    info.header.stamp = image.header.stamp;
    infos.publish(info);
    images.publish(image);
    ASSERT_TRUE(s.wait_outputs<ImageFrame>("image", k + 1)) << c.encoding;
    const auto out = s.ctx().outputs<ImageFrame>("image");
    const ImageFrame& frame = *out[k].second;
    EXPECT_EQ(out[k].first, t0 + static_cast<int64_t>(k) * 10'000'000 - s.graph_start()) << c.encoding;
    ASSERT_EQ(frame.pixels.type(), c.cv_type) << c.encoding;
    ASSERT_EQ(frame.pixels.cols, 3);
    ASSERT_EQ(frame.pixels.rows, 2);
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 3; ++x) {
        const uint8_t* src = &image.data[y * image.step + x * c.channels * c.bytes];
        if (c.encoding == "rgb8") {
          EXPECT_EQ(frame.pixels.at<cv::Vec3b>(y, x), cv::Vec3b(src[0], src[1], src[2])) << c.encoding;
        } else if (c.encoding == "bgr8" || c.encoding == "bgra8") {
          EXPECT_EQ(frame.pixels.at<cv::Vec3b>(y, x), cv::Vec3b(src[2], src[1], src[0])) << c.encoding;
        } else if (c.encoding == "mono8") {
          EXPECT_EQ(frame.pixels.at<uint8_t>(y, x), src[0]);
        } else if (c.encoding == "16UC1") {
          uint16_t v;
          std::memcpy(&v, src, 2);
          EXPECT_EQ(frame.pixels.at<uint16_t>(y, x), v);
        } else {
          float v;
          std::memcpy(&v, src, 4);
          EXPECT_EQ(frame.pixels.at<float>(y, x), v);
        }
      }
    }
    EXPECT_DOUBLE_EQ(frame.camera.fx(), 521.5);
    EXPECT_DOUBLE_EQ(frame.camera.fy(), 520.5);
    EXPECT_DOUBLE_EQ(frame.camera.cx(), 1.25);
    EXPECT_DOUBLE_EQ(frame.camera.cy(), 0.75);
    EXPECT_EQ(frame.camera.header().stamp_ns(), out[k].first);
    EXPECT_DOUBLE_EQ(frame.camera.t_r_c().position().z(), 0.75) << "T_R_C from the parameters";
  }
  const auto camera_infos = s.ctx().outputs<msg::CameraInfo>("camera_info");
  ASSERT_EQ(camera_infos.size(), cases.size());
  EXPECT_EQ(camera_infos[0].first, t0 - s.graph_start());
  EXPECT_EQ(camera_infos[0].second->width(), 3u);
}

TEST(RosSubscriber, AnImageWithoutItsCameraInfoWaitsAndThenTakesTheLatest) {
  Subscribed s("/wait", [](FakeProcessContext& c) { c.set_param("camera_info_wait_s", 0.05); });
  ASSERT_TRUE(s.open().ok());
  ros::Publisher images = advertise_connected<sensor_msgs::Image>(s, "/wait/image");
  ros::Publisher infos = advertise_connected<sensor_msgs::CameraInfo>(s, "/wait/camera_info");
  sensor_msgs::CameraInfo info = make_camera_info();
  info.header.stamp = ros_time(s.graph_start() + 10'000'000);
  infos.publish(info);
  ASSERT_TRUE(s.wait_outputs<msg::CameraInfo>("camera_info", 1));
  sensor_msgs::Image image = make_image("rgb8", 3, 1);
  image.header.stamp = ros_time(s.graph_start() + 5'000'000);  // before the info: no info of its own stamp will come
  images.publish(image);
  ASSERT_TRUE(s.wait_outputs<ImageFrame>("image", 1));
  EXPECT_DOUBLE_EQ(s.ctx().outputs<ImageFrame>("image")[0].second->camera.fx(), 521.5);
}

geometry_msgs::PoseStamped make_pose(int64_t stamp_ns, double x, double y, double yaw) {
  geometry_msgs::PoseStamped p;
  p.header.stamp = ros_time(stamp_ns);
  p.header.frame_id = "world";
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.position.z = 0.1;
  p.pose.orientation.w = std::cos(yaw / 2);
  p.pose.orientation.z = std::sin(yaw / 2);
  return p;
}

TEST(RosSubscriber, PoseStampedRobotAndBoxPosesArriveInWWithTheirStampsAndTheRobotsVelocities) {
  Subscribed s("/vrpn", [](FakeProcessContext& c) { c.set_param("image_topic", std::string()); });
  ASSERT_TRUE(s.open().ok());
  ros::Publisher robot = advertise_connected<geometry_msgs::PoseStamped>(s, "/vrpn/robot");
  ros::Publisher box = advertise_connected<geometry_msgs::PoseStamped>(s, "/vrpn/box");
  const int64_t t0 = s.graph_start() + 50'000'000;
  // The robot drives 0.5 m/s along its heading (yaw 0.3 rad) and turns at 0.2 rad/s, sampled at 100 Hz.
  for (int k = 0; k < 10; ++k) {
    const double t = k * 0.01;
    robot.publish(make_pose(t0 + k * 10'000'000, 1 + 0.5 * t * std::cos(0.3), 2 + 0.5 * t * std::sin(0.3),
                            0.3 + 0.2 * t));
  }
  box.publish(make_pose(t0 + 5'000'000, 3, 4, -0.5));
  ASSERT_TRUE(s.wait_outputs<msg::Pose>("robot_pose", 10));
  ASSERT_TRUE(s.wait_outputs<msg::Pose>("object_pose", 1));
  const auto poses = s.ctx().outputs<msg::Pose>("robot_pose");
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(poses[k].first, t0 + k * 10'000'000 - s.graph_start());
    EXPECT_EQ(poses[k].second->header().frame_id(), "W");
    EXPECT_EQ(poses[k].second->child_frame_id(), "R");
  }
  EXPECT_NEAR(poses[0].second->position().x(), 1.0, 1e-12);
  EXPECT_NEAR(poses[0].second->position().z(), 0.1, 1e-12);
  const auto states = s.ctx().outputs<msg::RobotState>("robot_state");
  ASSERT_EQ(states.size(), 10u);
  EXPECT_NEAR(states.back().second->v(), 0.5, 0.01);
  EXPECT_NEAR(states.back().second->w(), 0.2, 1e-6);
  EXPECT_NEAR(states.back().second->theta(), 0.3 + 0.2 * 0.09, 1e-9);
  const auto boxes = s.ctx().outputs<msg::Pose>("object_pose");
  EXPECT_EQ(boxes[0].first, t0 + 5'000'000 - s.graph_start());
  EXPECT_EQ(boxes[0].second->child_frame_id(), "O");
  EXPECT_NEAR(boxes[0].second->position().y(), 4.0, 1e-12);
  EXPECT_NEAR(boxes[0].second->orientation().z(), std::sin(-0.25), 1e-12);
}

TEST(RosSubscriber, OdometryGivesTheRobotStateItsTwistAndTfPicksTheBoxFrame) {
  Subscribed s("/odom", [](FakeProcessContext& c) {
    c.set_param("image_topic", std::string());
    c.set_param("robot_pose_message", std::string("odometry"));
    c.set_param("object_pose_message", std::string("tf"));
    c.set_param("object_tf_frame", std::string("box"));
  });
  ASSERT_TRUE(s.open().ok());
  ros::Publisher odom = advertise_connected<nav_msgs::Odometry>(s, "/odom/robot");
  ros::Publisher tf = advertise_connected<tf2_msgs::TFMessage>(s, "/odom/box");
  const int64_t t0 = s.graph_start() + 20'000'000;
  nav_msgs::Odometry o;
  o.header.stamp = ros_time(t0);
  o.header.frame_id = "odom";
  o.child_frame_id = "base_link";
  o.pose.pose.position.x = 1.5;
  o.pose.pose.orientation.w = 1;
  o.twist.twist.linear.x = 0.4;
  o.twist.twist.angular.z = -0.1;
  odom.publish(o);
  tf2_msgs::TFMessage m;
  m.transforms.resize(2);
  for (auto& t : m.transforms) {
    t.header.stamp = ros_time(t0 + 1'000'000);
    t.header.frame_id = "world";
    t.transform.rotation.w = 1;
  }
  m.transforms[0].child_frame_id = "husky";
  m.transforms[0].transform.translation.x = 9;
  m.transforms[1].child_frame_id = "box";
  m.transforms[1].transform.translation.x = 2.5;
  tf.publish(m);
  ASSERT_TRUE(s.wait_outputs<msg::RobotState>("robot_state", 1));
  ASSERT_TRUE(s.wait_outputs<msg::Pose>("object_pose", 1));
  const auto state = s.ctx().outputs<msg::RobotState>("robot_state")[0];
  EXPECT_EQ(state.first, t0 - s.graph_start());
  EXPECT_DOUBLE_EQ(state.second->x(), 1.5);
  EXPECT_DOUBLE_EQ(state.second->v(), 0.4);
  EXPECT_DOUBLE_EQ(state.second->w(), -0.1);
  const auto box = s.ctx().outputs<msg::Pose>("object_pose")[0];
  EXPECT_EQ(box.first, t0 + 1'000'000 - s.graph_start());
  EXPECT_DOUBLE_EQ(box.second->position().x(), 2.5) << "the box frame, not the other transform";
}

TEST(RosSubscriber, AMessageOfAnotherTypeIsRejectedCountedAndNamed) {
  Subscribed s("/wrong");
  ASSERT_TRUE(s.open().ok());
  ros::Publisher twist = advertise_connected<geometry_msgs::Twist>(s, "/wrong/image");
  twist.publish(geometry_msgs::Twist());
  twist.publish(geometry_msgs::Twist());
  ASSERT_TRUE(spin_until([&] { return s.ctx().log_text().find("rejected") != std::string::npos; }, [&] { s.tick(); }));
  spin_until([] { return false; }, [&] { s.tick(); }, 0.2);
  EXPECT_NE(s.ctx().log_text().find("a message on /wrong/image rejected, it is a geometry_msgs/Twist, not a "
                                    "sensor_msgs/Image"),
            std::string::npos)
      << s.ctx().log_text();
  EXPECT_TRUE(s.ctx().outputs<ImageFrame>("image").empty());
  ASSERT_TRUE(s.node().close(s.ctx()).ok());
  EXPECT_EQ(s.ctx().metrics().at("image_rejected"), 2.0);
  EXPECT_EQ(s.ctx().metrics().at("image_received"), 2.0);
}

TEST(RosSubscriber, ATopicAdvertisedWithAnotherTypeIsAnErrorAtOpen) {
  std::shared_ptr<RosSession> session;
  ASSERT_TRUE(RosSession::acquire({}, &session).ok());
  ros::Publisher twist = session->handle().advertise<geometry_msgs::Twist>("/typed/robot", 1);
  RosSubscriberNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("image_topic", std::string());
  ctx.set_param("robot_pose_topic", std::string("/typed/robot"));
  const Status status = node.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("robot_pose: topic /typed/robot is advertised as geometry_msgs/Twist, not "
                                  "geometry_msgs/PoseStamped"),
            std::string::npos)
      << status.message();
}

TEST(RosSubscriber, StampsBeforeTheGraphStartAndOutOfOrderAreRejected) {
  Subscribed s("/stale", [](FakeProcessContext& c) { c.set_param("image_topic", std::string()); });
  ASSERT_TRUE(s.open().ok());
  ros::Publisher box = advertise_connected<geometry_msgs::PoseStamped>(s, "/stale/box");
  box.publish(make_pose(0, 1, 1, 0));  // stamp never set
  box.publish(make_pose(s.graph_start() + 30'000'000, 1, 1, 0));
  ASSERT_TRUE(s.wait_outputs<msg::Pose>("object_pose", 1));
  box.publish(make_pose(s.graph_start() + 20'000'000, 2, 2, 0));  // older than the one emitted
  box.publish(make_pose(s.graph_start() + 40'000'000, 3, 3, 0));
  ASSERT_TRUE(s.wait_outputs<msg::Pose>("object_pose", 2));
  const auto out = s.ctx().outputs<msg::Pose>("object_pose");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].first, 40'000'000);
  ASSERT_TRUE(s.node().close(s.ctx()).ok());
  EXPECT_EQ(s.ctx().metrics().at("object_pose_rejected"), 2.0);
  EXPECT_NE(s.ctx().log_text().find("before the graph started"), std::string::npos) << s.ctx().log_text();
  EXPECT_NE(s.ctx().log_text().find("older than the last one emitted"), std::string::npos) << s.ctx().log_text();
}

TEST(RosSubscriber, NoMasterIsAnErrorAtOpenWithinTheTimeout) {
  RosSubscriberNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("master_uri", "http://127.0.0.1:" + std::to_string(ros_bridge::testing::free_local_port()));
  ctx.set_param("master_timeout_s", 0.3);
  const auto t0 = std::chrono::steady_clock::now();
  const Status status = node.open(ctx);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no ROS master answers at http://127.0.0.1:"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace pushflow::ros_subscriber
