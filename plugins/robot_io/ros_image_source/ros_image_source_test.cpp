// ros_image_source against a real rosmaster (started on a free port for this binary): an image arrives in the
// graph with its pixels, the K of the latest camera_info, T_R_C and its stamp mapped to graph time; an image before
// any camera_info, one of another size and a message of another type are rejected, counted and named; no master
// is an error within the timeout.
#include "ros_image_source_node.h"

#include <ros_bridge/testing/ticked_source.h>

#include <geometry_msgs/Twist.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>

namespace pushflow::ros_image_source {
namespace {

using ros_bridge::RosSession;
using ros_bridge::testing::ros_time;
using ros_bridge::testing::RosmasterEnvironment;
using testing::FakeProcessContext;
using Source = ros_bridge::testing::TickedSource<RosImageSourceNode>;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

// A source on its own topics (a test's prefix keeps them apart from other tests' publishers).
std::function<void(FakeProcessContext&)> topics(const std::string& prefix) {
  return [prefix](FakeProcessContext& c) {
    c.set_param("image_topic", prefix + "/image");
    c.set_param("camera_info_topic", prefix + "/camera_info");
  };
}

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

sensor_msgs::CameraInfo make_camera_info(double fx = 521.5) {
  sensor_msgs::CameraInfo info;
  info.width = 3;
  info.height = 2;
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {fx, 0, 1.25, 0, 520.5, 0.75, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {fx, 0, 1.25, 0, 0, 520.5, 0.75, 0, 0, 0, 1, 0};
  return info;
}

TEST(RosImageSource, IsASourceWithTheImageAndCameraInfoPortsOfSimWorld) {
  RosImageSourceNode node;
  const NodeContract& c = node.contract();
  EXPECT_TRUE(c.is_source);
  EXPECT_TRUE(c.inputs.empty());
  ASSERT_EQ(c.outputs.size(), 2u);
  EXPECT_EQ(c.find_output("image")->type.name, "pushflow.ImageFrame");
  EXPECT_EQ(c.find_output("camera_info")->type.name, "pushflow.msg.CameraInfo");
}

TEST(RosImageSource, ImagesOfEveryEncodingArriveWithTheirPixelsKAndStamps) {
  Source s(topics("/enc"));
  ASSERT_TRUE(s.open().ok()) << s.ctx().log_text();
  ros::Publisher images = s.advertise_connected<sensor_msgs::Image>("/enc/image");
  ros::Publisher infos = s.advertise_connected<sensor_msgs::CameraInfo>("/enc/camera_info");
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
    ASSERT_TRUE(s.wait_outputs<msg::CameraInfo>("camera_info", k + 1)) << c.encoding;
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
    EXPECT_EQ(frame.camera.t_r_c().child_frame_id(), "C");
  }
  const auto camera_infos = s.ctx().outputs<msg::CameraInfo>("camera_info");
  ASSERT_EQ(camera_infos.size(), cases.size());
  EXPECT_EQ(camera_infos[0].first, t0 - s.graph_start());
  EXPECT_EQ(camera_infos[0].second->header().stamp_ns(), t0 - s.graph_start());
  EXPECT_EQ(camera_infos[0].second->width(), 3u);
  EXPECT_DOUBLE_EQ(camera_infos[0].second->t_r_c().position().x(), 0.2);
}

TEST(RosImageSource, AnImageTakesTheLatestCameraInfoAndOneBeforeAnyIsCountedNotEmitted) {
  Source s(topics("/latest"));
  ASSERT_TRUE(s.open().ok());
  ros::Publisher images = s.advertise_connected<sensor_msgs::Image>("/latest/image");
  ros::Publisher infos = s.advertise_connected<sensor_msgs::CameraInfo>("/latest/camera_info");
  sensor_msgs::Image image = make_image("rgb8", 3, 1);
  image.header.stamp = ros_time(s.graph_start() + 5'000'000);
  images.publish(image);
  ASSERT_TRUE(ros_bridge::testing::spin_until(
      [&] { return s.ctx().log_text().find("no camera_info has arrived") != std::string::npos; }, [&] { s.tick(); }));
  EXPECT_TRUE(s.ctx().outputs<ImageFrame>("image").empty());
  // Two calibrations, each followed by an image stamped before it: an image takes the latest received, whatever
  // its stamp.
  for (const double fx : {300.0, 400.0}) {
    sensor_msgs::CameraInfo info = make_camera_info(fx);
    info.header.stamp = ros_time(s.graph_start() + static_cast<int64_t>(fx) * 100'000);
    infos.publish(info);
    ASSERT_TRUE(s.wait_outputs<msg::CameraInfo>("camera_info", fx == 300.0 ? 1 : 2));
    image.header.stamp = ros_time(s.graph_start() + static_cast<int64_t>(fx) * 10'000);
    images.publish(image);
    ASSERT_TRUE(s.wait_outputs<ImageFrame>("image", fx == 300.0 ? 1 : 2));
  }
  const auto out = s.ctx().outputs<ImageFrame>("image");
  EXPECT_DOUBLE_EQ(out[0].second->camera.fx(), 300.0);
  EXPECT_DOUBLE_EQ(out[1].second->camera.fx(), 400.0);
  EXPECT_EQ(out[1].second->camera.header().stamp_ns(), 4'000'000) << "the image's stamp, not the camera_info's";
  ASSERT_TRUE(s.close().ok());
  EXPECT_EQ(s.ctx().metrics().at("image_received"), 3.0);
  EXPECT_EQ(s.ctx().metrics().at("image_rejected"), 1.0);
  EXPECT_EQ(s.ctx().metrics().at("camera_info_received"), 2.0);
  EXPECT_EQ(s.ctx().metrics().at("camera_info_rejected"), 0.0);
}

TEST(RosImageSource, AnImageOfAnotherSizeThanItsCameraInfoAndADistortedCalibrationAreRejected) {
  Source s(topics("/size"));
  ASSERT_TRUE(s.open().ok());
  ros::Publisher images = s.advertise_connected<sensor_msgs::Image>("/size/image");
  ros::Publisher infos = s.advertise_connected<sensor_msgs::CameraInfo>("/size/camera_info");
  sensor_msgs::CameraInfo distorted = make_camera_info();
  distorted.header.stamp = ros_time(s.graph_start() + 1'000'000);
  distorted.D[0] = 0.1;
  infos.publish(distorted);
  sensor_msgs::CameraInfo info = make_camera_info();
  info.header.stamp = ros_time(s.graph_start() + 2'000'000);
  info.width = 4;
  infos.publish(info);
  ASSERT_TRUE(s.wait_outputs<msg::CameraInfo>("camera_info", 1));
  sensor_msgs::Image image = make_image("rgb8", 3, 1);
  image.header.stamp = ros_time(s.graph_start() + 3'000'000);
  images.publish(image);
  ASSERT_TRUE(ros_bridge::testing::spin_until(
      [&] { return s.ctx().log_text().find("its camera_info 4 x 2") != std::string::npos; }, [&] { s.tick(); }))
      << s.ctx().log_text();
  EXPECT_NE(s.ctx().log_text().find("camera_info: a message on /size/camera_info rejected"), std::string::npos)
      << s.ctx().log_text();
  EXPECT_NE(s.ctx().log_text().find("image: a message on /size/image rejected, it is 3 x 2 px"), std::string::npos)
      << s.ctx().log_text();
  EXPECT_TRUE(s.ctx().outputs<ImageFrame>("image").empty());
  EXPECT_EQ(s.ctx().outputs<msg::CameraInfo>("camera_info").size(), 1u);
}

TEST(RosImageSource, AMessageOfAnotherTypeIsRejectedCountedAndNamed) {
  Source s(topics("/wrong"));
  ASSERT_TRUE(s.open().ok());
  ros::Publisher twist = s.advertise_connected<geometry_msgs::Twist>("/wrong/image");
  twist.publish(geometry_msgs::Twist());
  twist.publish(geometry_msgs::Twist());
  ASSERT_TRUE(ros_bridge::testing::spin_until(
      [&] { return s.ctx().log_text().find("rejected") != std::string::npos; }, [&] { s.tick(); }));
  s.tick_for(0.2);
  EXPECT_NE(s.ctx().log_text().find("image: a message on /wrong/image rejected, it is a geometry_msgs/Twist, not a "
                                    "sensor_msgs/Image"),
            std::string::npos)
      << s.ctx().log_text();
  EXPECT_TRUE(s.ctx().outputs<ImageFrame>("image").empty());
  ASSERT_TRUE(s.close().ok());
  EXPECT_EQ(s.ctx().metrics().at("image_rejected"), 2.0);
  EXPECT_EQ(s.ctx().metrics().at("image_received"), 2.0);
  EXPECT_NE(s.ctx().log_text().find("image: 2 of 2 messages on /wrong/image rejected"), std::string::npos)
      << s.ctx().log_text();
}

TEST(RosImageSource, ATopicAdvertisedWithAnotherTypeIsAnErrorAtOpen) {
  std::shared_ptr<RosSession> session;
  ASSERT_TRUE(RosSession::acquire({}, &session).ok());
  ros::Publisher twist = session->handle().advertise<geometry_msgs::Twist>("/typed/camera_info", 1);
  RosImageSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_info_topic", std::string("/typed/camera_info"));
  const Status status = node.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("camera_info: topic /typed/camera_info is advertised as geometry_msgs/Twist, not "
                                  "sensor_msgs/CameraInfo"),
            std::string::npos)
      << status.message();
}

TEST(RosImageSource, BadParametersAreErrorsAtOpen) {
  for (const auto& [param, value] : std::vector<std::pair<std::string, ParamValue>>{
           {"image_topic", std::string()},
           {"camera_info_topic", std::string()},
           {"camera_position_m", std::vector<double>{1, 2}},
           {"camera_rotation_wxyz", std::vector<double>{2, 0, 0, 0}}}) {
    RosImageSourceNode node;
    FakeProcessContext ctx(node);
    ctx.set_param(param, value);
    const Status status = node.open(ctx);
    EXPECT_FALSE(status.ok()) << param;
    EXPECT_NE(status.message().find(param), std::string::npos) << param << ": " << status.message();
    if (status.ok()) (void)node.close(ctx);
  }
}

TEST(RosImageSource, NoMasterIsAnErrorAtOpenWithinTheTimeout) {
  RosImageSourceNode node;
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
}  // namespace pushflow::ros_image_source
