// ros_image_publisher against a real rosmaster: a frame arrives as sensor_msgs/Image with its pixels and encoding
// and a CameraInfo with its K, both with the frame's stamp in ROS time.
#include "ros_image_publisher_node.h"

#include <pushflow/testing/fake_process_context.h>
#include <ros_bridge/testing/rosmaster.h>

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <gtest/gtest.h>

namespace pushflow::ros_image_publisher {
namespace {

using ros_bridge::RosSession;
using ros_bridge::testing::RosmasterEnvironment;
using ros_bridge::testing::send_until;
using ros_bridge::testing::spin_until;
using testing::FakeProcessContext;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

int64_t ns_of(const ros::Time& t) { return static_cast<int64_t>(t.sec) * 1'000'000'000 + t.nsec; }

ImageFrame frame() {
  ImageFrame f;
  f.pixels = cv::Mat(2, 3, CV_8UC3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) f.pixels.at<cv::Vec3b>(y, x) = cv::Vec3b(10 * x, 20 * y, 7);
  f.camera.set_width(3);
  f.camera.set_height(2);
  f.camera.set_fx(100);
  f.camera.set_fy(101);
  f.camera.set_cx(1.5);
  f.camera.set_cy(1.0);
  return f;
}

TEST(RosImagePublisher, AFrameArrivesAsImageAndCameraInfoWithOneStamp) {
  for (const std::string encoding : {"", "bgr8"}) {
    const std::string prefix = "/cam" + encoding;
    RosImagePublisherNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("image_topic", prefix + "/image");
    ctx.set_param("camera_info_topic", prefix + "/camera_info");
    ctx.set_param("encoding", encoding);
    ASSERT_TRUE(node.open(ctx).ok()) << ctx.log_text();
    std::shared_ptr<RosSession> session;
    ASSERT_TRUE(RosSession::acquire({}, &session).ok());
    ros::CallbackQueue queue;
    std::vector<sensor_msgs::Image> images;
    std::vector<sensor_msgs::CameraInfo> infos;
    ros::SubscribeOptions a, b;
    a.init<sensor_msgs::Image>(prefix + "/image", 4, [&](const sensor_msgs::Image::ConstPtr& m) { images.push_back(*m); });
    b.init<sensor_msgs::CameraInfo>(prefix + "/camera_info", 4,
                                    [&](const sensor_msgs::CameraInfo::ConstPtr& m) { infos.push_back(*m); });
    a.callback_queue = b.callback_queue = &queue;
    ros::Subscriber sa = session->handle().subscribe(a), sb = session->handle().subscribe(b);
    ASSERT_TRUE(spin_until([&] { return sa.getNumPublishers() > 0 && sb.getNumPublishers() > 0; }));
    ctx.set_stamp_ns(40'000'000);
    ctx.set_input("image", frame(), 40'000'000);
    ASSERT_TRUE(send_until([&] { EXPECT_TRUE(node.process(ctx).ok()); },
                           [&] { return !images.empty() && !infos.empty(); }, [&] { queue.callAvailable(); }));
    const int64_t start = *session->graph_start_ros_ns();
    const sensor_msgs::Image& image = images[0];
    EXPECT_EQ(ns_of(image.header.stamp), start + 40'000'000);
    EXPECT_EQ(ns_of(infos[0].header.stamp), start + 40'000'000);
    EXPECT_EQ(image.header.frame_id, "zed_left_camera_optical_frame");
    EXPECT_EQ(image.encoding, encoding.empty() ? "rgb8" : encoding);
    ASSERT_EQ(image.width, 3u);
    ASSERT_EQ(image.height, 2u);
    const uint8_t* px = &image.data[1 * image.step + 2 * 3];  // (x 2, y 1)
    if (encoding.empty()) {
      EXPECT_EQ(px[0], 20);
      EXPECT_EQ(px[1], 20);
      EXPECT_EQ(px[2], 7);
    } else {
      EXPECT_EQ(px[0], 7);
      EXPECT_EQ(px[2], 20);
    }
    EXPECT_DOUBLE_EQ(infos[0].K[0], 100);
    EXPECT_DOUBLE_EQ(infos[0].K[4], 101);
    EXPECT_DOUBLE_EQ(infos[0].K[2], 1.5);
    ASSERT_TRUE(node.close(ctx).ok());
  }
}

TEST(RosImagePublisher, AnEncodingThatDoesNotFitIsAnError) {
  RosImagePublisherNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("encoding", std::string("yuv422"));
  const Status status = node.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("encoding: 'yuv422'"), std::string::npos) << status.message();
  ctx.set_param("encoding", std::string("mono8"));
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_input("image", frame(), 0);
  EXPECT_FALSE(node.process(ctx).ok()) << "mono8 does not fit a CV_8UC3 frame";
  ASSERT_TRUE(node.close(ctx).ok());
}

}  // namespace
}  // namespace pushflow::ros_image_publisher
