#include "ros_messages/ros_messages.h"

#include <pushflow/pose_conversions.h>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <vector>

namespace pushflow::ros_messages {
namespace {

msg::Header header(int64_t stamp_ns, const std::string& frame) {
  msg::Header h;
  h.set_stamp_ns(stamp_ns);
  h.set_frame_id(frame);
  return h;
}

msg::Pose pose(double x, double y, double z, double yaw_rad, int64_t stamp_ns) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return pose_to_msg(T, stamp_ns, "W", "O");
}

void expect_same_pose(const msg::Pose& a, const msg::Pose& b) {
  EXPECT_EQ(a.header().stamp_ns(), b.header().stamp_ns());
  EXPECT_EQ(a.header().frame_id(), b.header().frame_id());
  EXPECT_EQ(a.child_frame_id(), b.child_frame_id());
  EXPECT_EQ(a.position().x(), b.position().x());
  EXPECT_EQ(a.position().y(), b.position().y());
  EXPECT_EQ(a.position().z(), b.position().z());
  EXPECT_EQ(a.orientation().w(), b.orientation().w());
  EXPECT_EQ(a.orientation().x(), b.orientation().x());
  EXPECT_EQ(a.orientation().y(), b.orientation().y());
  EXPECT_EQ(a.orientation().z(), b.orientation().z());
}

// A frame whose every byte differs, so a swapped channel or a shifted row shows.
cv::Mat pattern(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  uint8_t* p = m.data;
  for (size_t i = 0; i < m.total() * m.elemSize(); ++i) p[i] = static_cast<uint8_t>(i * 7 + 3);
  return m;
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::countNonZero(a.reshape(1) != b.reshape(1)) == 0;
}

TEST(RosMessages, StampsMapOneToOneOntoRosTime) {
  for (int64_t ns : {int64_t{0}, int64_t{1}, int64_t{999'999'999}, int64_t{1'000'000'000}, int64_t{1'702'000'123'456'789'012}}) {
    ros::Time t;
    ASSERT_TRUE(to_ros_time(ns, &t).ok()) << ns;
    EXPECT_EQ(t.sec, static_cast<uint32_t>(ns / 1'000'000'000));
    EXPECT_EQ(t.nsec, static_cast<uint32_t>(ns % 1'000'000'000));
    EXPECT_EQ(from_ros_time(t), ns);
    EXPECT_EQ(t.toNSec(), static_cast<uint64_t>(ns));
  }
  ros::Time t;
  const Status before = to_ros_time(-5, &t);
  EXPECT_FALSE(before.ok());
  EXPECT_NE(before.message().find("-5 ns is before 1970"), std::string::npos) << before.message();
  EXPECT_FALSE(to_ros_time(std::numeric_limits<int64_t>::max(), &t).ok());
}

TEST(RosMessages, HeaderKeepsStampAndFrame) {
  std_msgs::Header h;
  ASSERT_TRUE(to_ros_header(header(1'500'000'042, "map"), &h).ok());
  EXPECT_EQ(h.frame_id, "map");
  EXPECT_EQ(h.stamp, ros::Time(1, 500'000'042));
  const msg::Header back = from_ros_header(h);
  EXPECT_EQ(back.stamp_ns(), 1'500'000'042);
  EXPECT_EQ(back.frame_id(), "map");
}

TEST(RosMessages, EveryEncodingRoundTripsItsPixels) {
  struct Case {
    std::string encoding;
    int type;
    int ros_channels;
    size_t ros_pixel_bytes;
  };
  for (const Case& c : {Case{"rgb8", CV_8UC3, 3, 3}, Case{"bgr8", CV_8UC3, 3, 3}, Case{"bgra8", CV_8UC3, 4, 4},
                        Case{"mono8", CV_8UC1, 1, 1}, Case{"16UC1", CV_16UC1, 1, 2}, Case{"32FC1", CV_32FC1, 1, 4}}) {
    SCOPED_TRACE(c.encoding);
    ImageFrame frame;
    frame.pixels = pattern(5, 7, c.type);
    if (c.type == CV_32FC1) pattern(5, 7, CV_8UC1).convertTo(frame.pixels, CV_32FC1, 0.013);  // finite metres
    sensor_msgs::Image image;
    ASSERT_TRUE(to_ros_image(frame, header(42, "C"), c.encoding, &image).ok());
    EXPECT_EQ(image.encoding, c.encoding);
    EXPECT_EQ(image.width, 7u);
    EXPECT_EQ(image.height, 5u);
    EXPECT_EQ(image.step, 7 * c.ros_pixel_bytes);
    EXPECT_EQ(image.data.size(), 5 * 7 * c.ros_pixel_bytes);
    EXPECT_EQ(image.header.stamp, ros::Time(0, 42));
    EXPECT_EQ(image.header.frame_id, "C");
    ImageFrame back;
    ASSERT_TRUE(from_ros_image(image, "/camera", &back).ok());
    EXPECT_TRUE(equal(back.pixels, frame.pixels));
  }
}

TEST(RosMessages, ColourOrderFollowsTheEncoding) {
  ImageFrame frame;
  frame.pixels = cv::Mat(1, 1, CV_8UC3, cv::Scalar(10, 20, 30));  // R 10, G 20, B 30
  sensor_msgs::Image bgr, bgra, rgb;
  ASSERT_TRUE(to_ros_image(frame, header(0, "C"), "bgr8", &bgr).ok());
  ASSERT_TRUE(to_ros_image(frame, header(0, "C"), "bgra8", &bgra).ok());
  ASSERT_TRUE(to_ros_image(frame, header(0, "C"), "", &rgb).ok());
  EXPECT_EQ(rgb.encoding, "rgb8");
  EXPECT_EQ(rgb.data, (std::vector<uint8_t>{10, 20, 30}));
  EXPECT_EQ(bgr.data, (std::vector<uint8_t>{30, 20, 10}));
  EXPECT_EQ(bgra.data, (std::vector<uint8_t>{30, 20, 10, 255}));
  // A ZED frame with its alpha: read as RGB, alpha dropped.
  bgra.data = {1, 2, 3, 77};
  ImageFrame back;
  ASSERT_TRUE(from_ros_image(bgra, "/zed/left", &back).ok());
  ASSERT_EQ(back.pixels.type(), CV_8UC3);
  EXPECT_EQ(back.pixels.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 2, 1));
}

TEST(RosMessages, DefaultEncodingFollowsThePixelType) {
  EXPECT_EQ(default_encoding(cv::Mat(1, 1, CV_8UC3)), "rgb8");
  EXPECT_EQ(default_encoding(cv::Mat(1, 1, CV_8UC1)), "mono8");
  EXPECT_EQ(default_encoding(cv::Mat(1, 1, CV_16UC1)), "16UC1");
  EXPECT_EQ(default_encoding(cv::Mat(1, 1, CV_32FC1)), "32FC1");
  EXPECT_EQ(default_encoding(cv::Mat(1, 1, CV_64FC1)), "");
  EXPECT_EQ(supported_encodings(), (std::vector<std::string>{"rgb8", "bgr8", "bgra8", "mono8", "16UC1", "32FC1"}));
}

TEST(RosMessages, PaddedRowsAreReadWithTheirStep) {
  sensor_msgs::Image image;
  image.encoding = "mono8";
  image.width = 3;
  image.height = 2;
  image.step = 4;
  image.data = {1, 2, 3, 99, 4, 5, 6, 99};
  ImageFrame frame;
  ASSERT_TRUE(from_ros_image(image, "/mask", &frame).ok());
  EXPECT_TRUE(equal(frame.pixels, (cv::Mat_<uint8_t>(2, 3) << 1, 2, 3, 4, 5, 6)));
}

TEST(RosMessages, BigEndianDepthIsSwapped) {
  sensor_msgs::Image image;
  image.encoding = "16UC1";
  image.width = 1;
  image.height = 1;
  image.step = 2;
  image.is_bigendian = 1;
  image.data = {0x01, 0x02};
  ImageFrame frame;
  ASSERT_TRUE(from_ros_image(image, "/depth", &frame).ok());
  EXPECT_EQ(frame.pixels.at<uint16_t>(0, 0), 0x0102);
}

TEST(RosMessages, BadImagesAreErrorsThatSayWhatIsWrong) {
  sensor_msgs::Image image;
  image.encoding = "yuv422";
  image.width = 2;
  image.height = 2;
  image.step = 4;
  image.data.resize(8);
  ImageFrame frame;
  Status s = from_ros_image(image, "/zed/image", &frame);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/zed/image: unknown image encoding 'yuv422'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("rgb8, bgr8, bgra8, mono8, 16UC1, 32FC1"), std::string::npos) << s.message();

  image.encoding = "rgb8";  // 2 x 2 rgb8 needs 6-byte rows
  s = from_ros_image(image, "/zed/image", &frame);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("step 4 bytes is shorter than a row"), std::string::npos) << s.message();

  image.step = 6;  // 12 bytes needed, 8 given
  s = from_ros_image(image, "/zed/image", &frame);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("needs 12 bytes of data, the message has 8"), std::string::npos) << s.message();

  image.width = 0;
  EXPECT_FALSE(from_ros_image(image, "/zed/image", &frame).ok());

  ImageFrame rgb;
  rgb.pixels = cv::Mat(2, 2, CV_8UC3);
  sensor_msgs::Image out;
  s = to_ros_image(rgb, header(0, "C"), "32FC1", &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("32FC1 needs CV_32FC1 pixels, the image is CV_8UC3"), std::string::npos) << s.message();
  s = to_ros_image(rgb, header(0, "C"), "jpeg", &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("unknown image encoding 'jpeg'"), std::string::npos) << s.message();
  EXPECT_FALSE(to_ros_image(ImageFrame{}, header(0, "C"), "", &out).ok());
  EXPECT_FALSE(to_ros_image(rgb, header(-1, "C"), "", &out).ok());
}

TEST(RosMessages, MillimetreDepthBecomesMetres) {
  cv::Mat mm = (cv::Mat_<uint16_t>(1, 3) << 0, 1500, 65535);
  cv::Mat m;
  ASSERT_TRUE(depth_in_metres(mm, "/depth", &m).ok());
  ASSERT_EQ(m.type(), CV_32FC1);
  EXPECT_EQ(m.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 1), 1.5f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 2), 65.535f);
  EXPECT_FALSE(depth_in_metres(cv::Mat(1, 1, CV_8UC1), "/depth", &m).ok());
}

TEST(RosMessages, CameraInfoRoundTripsThePinhole) {
  msg::CameraInfo camera = camera_info_to_msg(640, 360, 260.8, 261.0, 320.0, 180.5, Eigen::Isometry3d::Identity(), 7);
  *camera.mutable_header() = header(7, "C");
  sensor_msgs::CameraInfo info;
  ASSERT_TRUE(to_ros_camera_info(camera, &info).ok());
  EXPECT_EQ(info.K[0], 260.8);
  EXPECT_EQ(info.K[2], 320.0);
  EXPECT_EQ(info.K[4], 261.0);
  EXPECT_EQ(info.K[5], 180.5);
  EXPECT_EQ(info.K[8], 1.0);
  EXPECT_EQ(info.P[0], 260.8);
  EXPECT_EQ(info.P[6], 180.5);
  EXPECT_EQ(info.distortion_model, "plumb_bob");
  msg::CameraInfo back;
  ASSERT_TRUE(from_ros_camera_info(info, "/zed/camera_info", &back).ok());
  EXPECT_EQ(back.width(), 640u);
  EXPECT_EQ(back.height(), 360u);
  EXPECT_EQ(back.fx(), 260.8);
  EXPECT_EQ(back.fy(), 261.0);
  EXPECT_EQ(back.cx(), 320.0);
  EXPECT_EQ(back.cy(), 180.5);
  EXPECT_EQ(back.header().stamp_ns(), 7);
  EXPECT_EQ(back.header().frame_id(), "C");

  sensor_msgs::CameraInfo uncalibrated = info;
  uncalibrated.K = {};
  Status s = from_ros_camera_info(uncalibrated, "/zed/camera_info", &back);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/zed/camera_info: camera matrix K is not a calibration"), std::string::npos);
  sensor_msgs::CameraInfo distorted = info;
  distorted.D[0] = -0.17;
  s = from_ros_camera_info(distorted, "/zed/camera_info", &back);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("distortion coefficients are not zero"), std::string::npos) << s.message();
}

TEST(RosMessages, PoseStampedRoundTrips) {
  const msg::Pose p = pose(1.25, -0.5, 0.18, 0.7, 3'000'000'001);
  geometry_msgs::PoseStamped ros_pose;
  ASSERT_TRUE(to_ros_pose(p, &ros_pose).ok());
  EXPECT_EQ(ros_pose.header.frame_id, "W");
  EXPECT_EQ(ros_pose.pose.position.x, 1.25);
  EXPECT_EQ(ros_pose.pose.orientation.w, p.orientation().w());
  EXPECT_EQ(ros_pose.pose.orientation.z, p.orientation().z());
  msg::Pose back;
  ASSERT_TRUE(from_ros_pose(ros_pose, "O", "/mocap/box", &back).ok());
  expect_same_pose(back, p);

  ros_pose.pose.orientation = geometry_msgs::Quaternion();  // all zero: no rotation
  const Status s = from_ros_pose(ros_pose, "O", "/mocap/box", &back);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/mocap/box (W->O) is not a rotation"), std::string::npos) << s.message();
  ros_pose.pose.orientation.w = 1;
  ros_pose.pose.position.y = std::nan("");
  EXPECT_FALSE(from_ros_pose(ros_pose, "O", "/mocap/box", &back).ok());
}

TEST(RosMessages, OdometryRoundTripsPoseAndPlanarState) {
  msg::Pose p = pose(2.0, 1.0, 0.0, -2.5, 12);
  p.set_child_frame_id("R");
  nav_msgs::Odometry odometry;
  ASSERT_TRUE(to_ros_odometry(p, &odometry).ok());
  EXPECT_EQ(odometry.child_frame_id, "R");
  EXPECT_EQ(odometry.twist.twist.linear.x, 0.0);
  msg::Pose back;
  ASSERT_TRUE(from_ros_odometry(odometry, "/odom", &back).ok());
  expect_same_pose(back, p);

  msg::RobotState state;
  *state.mutable_header() = header(99, "odom");
  state.set_x(0.5);
  state.set_y(-1.5);
  state.set_theta(3.0);
  state.set_v(0.4);
  state.set_w(-0.2);
  ASSERT_TRUE(to_ros_odometry(state, "base_link", &odometry).ok());
  EXPECT_EQ(odometry.header.frame_id, "odom");
  EXPECT_EQ(odometry.child_frame_id, "base_link");
  EXPECT_EQ(odometry.twist.twist.linear.x, 0.4);
  EXPECT_EQ(odometry.twist.twist.angular.z, -0.2);
  msg::RobotState state_back;
  ASSERT_TRUE(from_ros_odometry(odometry, "/odom", &state_back).ok());
  EXPECT_EQ(state_back.header().stamp_ns(), 99);
  EXPECT_EQ(state_back.header().frame_id(), "odom");
  EXPECT_EQ(state_back.x(), 0.5);
  EXPECT_EQ(state_back.y(), -1.5);
  EXPECT_NEAR(state_back.theta(), 3.0, 1e-12);
  EXPECT_EQ(state_back.v(), 0.4);
  EXPECT_EQ(state_back.w(), -0.2);

  odometry.twist.twist.angular.z = std::numeric_limits<double>::infinity();
  const Status s = from_ros_odometry(odometry, "/odom", &state_back);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/odom: twist has a non-finite value"), std::string::npos) << s.message();
}

// A Husky's wheel odometry as husky_control configures it (diagonal covariances, 1e6 for the axes it does not
// measure), with an x-y correlation: the planar part and its covariances over (x, y, yaw) and (v, w) are picked out.
TEST(RosMessages, OdometryKeepsThePlanarPartAndItsCovariances) {
  nav_msgs::Odometry ros;
  ros.header.stamp = ros::Time(12, 500);
  ros.header.frame_id = "odom";
  ros.child_frame_id = "base_link";
  ros.pose.pose.position.x = 1.25;
  ros.pose.pose.position.y = -0.5;
  ros.pose.pose.orientation.w = std::cos(0.35);
  ros.pose.pose.orientation.z = std::sin(0.35);  // yaw 0.7
  ros.twist.twist.linear.x = 0.4;
  ros.twist.twist.linear.y = 0.05;  // not a differential drive's: not read
  ros.twist.twist.angular.z = -0.3;
  const double pose_diagonal[6] = {0.001, 0.002, 1e6, 1e6, 1e6, 0.03};
  const double twist_diagonal[6] = {0.004, 0.001, 1e6, 1e6, 1e6, 1000};
  for (int i = 0; i < 6; ++i) {
    ros.pose.covariance[7 * i] = pose_diagonal[i];
    ros.twist.covariance[7 * i] = twist_diagonal[i];
  }
  ros.pose.covariance[1] = ros.pose.covariance[6] = 0.0005;   // x-y
  ros.pose.covariance[5] = ros.pose.covariance[30] = 0.0001;  // x-yaw
  ros.twist.covariance[5] = ros.twist.covariance[30] = -0.002;  // v-w
  msg::Odometry odometry;
  ASSERT_TRUE(from_ros_odometry(ros, "/husky_velocity_controller/odom", &odometry).ok());
  EXPECT_EQ(odometry.header().stamp_ns(), 12'000'000'500);
  EXPECT_EQ(odometry.header().frame_id(), "odom");
  EXPECT_EQ(odometry.child_frame_id(), "base_link");
  EXPECT_EQ(odometry.x(), 1.25);
  EXPECT_EQ(odometry.y(), -0.5);
  EXPECT_NEAR(odometry.theta(), 0.7, 1e-12);
  EXPECT_EQ(odometry.v(), 0.4);
  EXPECT_EQ(odometry.w(), -0.3);
  EXPECT_EQ(std::vector<double>(odometry.pose_covariance().begin(), odometry.pose_covariance().end()),
            (std::vector<double>{0.001, 0.0005, 0.0001, 0.0005, 0.002, 0, 0.0001, 0, 0.03}));
  EXPECT_EQ(std::vector<double>(odometry.twist_covariance().begin(), odometry.twist_covariance().end()),
            (std::vector<double>{0.004, -0.002, -0.002, 1000}));

  // Back to ROS: the same planar part, the picked entries in their places and zeros elsewhere.
  nav_msgs::Odometry written;
  ASSERT_TRUE(to_ros_odometry(odometry, &written).ok());
  EXPECT_EQ(written.header.stamp, ros.header.stamp);
  EXPECT_EQ(written.header.frame_id, "odom");
  EXPECT_EQ(written.child_frame_id, "base_link");
  EXPECT_NEAR(written.pose.pose.orientation.z, std::sin(0.35), 1e-12);
  EXPECT_EQ(written.twist.twist.linear.y, 0.0);
  EXPECT_EQ(written.pose.covariance[6], 0.0005);
  EXPECT_EQ(written.pose.covariance[35], 0.03);
  EXPECT_EQ(written.pose.covariance[14], 0.0) << "z is not the planar part's";
  EXPECT_EQ(written.twist.covariance[35], 1000);
  EXPECT_EQ(written.twist.covariance[30], -0.002);
  msg::Odometry again;
  ASSERT_TRUE(from_ros_odometry(written, "/odom", &again).ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(again, odometry)) << again.DebugString();

  // Zeros are ROS's "unknown": no covariance, so that odometry_ekf uses its own.
  ros.pose.covariance.fill(0.0);
  ros.twist.covariance.fill(0.0);
  ros.twist.covariance[14] = 1e6;  // an axis that is not picked
  ASSERT_TRUE(from_ros_odometry(ros, "/odom", &odometry).ok());
  EXPECT_EQ(odometry.pose_covariance_size(), 0);
  EXPECT_EQ(odometry.twist_covariance_size(), 0);
}

TEST(RosMessages, BadOdometryIsAnErrorThatSaysWhatIsWrong) {
  nav_msgs::Odometry ros;
  ros.header.stamp = ros::Time(1, 0);
  ros.pose.pose.orientation.w = 1;
  msg::Odometry odometry;
  struct Case {
    std::function<void(nav_msgs::Odometry*)> spoil;
    std::string named;
  };
  const Case cases[] = {
      {[](nav_msgs::Odometry* m) { m->pose.pose.orientation.w = 0; }, "/odom"},
      {[](nav_msgs::Odometry* m) { m->twist.twist.angular.z = std::nan(""); }, "/odom: twist has a non-finite value"},
      {[](nav_msgs::Odometry* m) { m->twist.covariance[35] = std::nan(""); },
       "/odom: twist covariance has a non-finite entry"},
      {[](nav_msgs::Odometry* m) { m->pose.covariance[0] = -0.1; }, "/odom: pose covariance has a negative variance"},
  };
  for (const Case& c : cases) {
    nav_msgs::Odometry bad = ros;
    c.spoil(&bad);
    const Status s = from_ros_odometry(bad, "/odom", &odometry);
    ASSERT_FALSE(s.ok()) << c.named;
    EXPECT_NE(s.message().find(c.named), std::string::npos) << s.message();
  }
  msg::Odometry three;
  three.add_twist_covariance(0.1);
  three.add_twist_covariance(0.0);
  three.add_twist_covariance(0.1);
  nav_msgs::Odometry out;
  Status s = to_ros_odometry(three, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("twist covariance has 3 entries, not 4"), std::string::npos) << s.message();
  three.clear_twist_covariance();
  three.set_v(std::numeric_limits<double>::infinity());
  s = to_ros_odometry(three, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("odometry has a non-finite value"), std::string::npos) << s.message();
}

TEST(RosMessages, ImuGivesTheAngularVelocityAndItsZVariance) {
  sensor_msgs::Imu ros;
  ros.header.stamp = ros::Time(3, 250);
  ros.header.frame_id = "imu_link";
  ros.angular_velocity.x = 0.01;
  ros.angular_velocity.y = -0.02;
  ros.angular_velocity.z = 0.45;
  ros.angular_velocity_covariance = {1e-4, 0, 0, 0, 2e-4, 0, 0, 0, 3e-5};
  ros.orientation.w = 1;
  ros.linear_acceleration.z = 9.81;
  msg::Imu imu;
  ASSERT_TRUE(from_ros_imu(ros, "/imu/data", &imu).ok());
  EXPECT_EQ(imu.header().stamp_ns(), 3'000'000'250);
  EXPECT_EQ(imu.header().frame_id(), "imu_link");
  EXPECT_EQ(imu.angular_velocity().x(), 0.01);
  EXPECT_EQ(imu.angular_velocity().y(), -0.02);
  EXPECT_EQ(imu.angular_velocity().z(), 0.45);
  EXPECT_EQ(imu.angular_velocity_variance(), 3e-5) << "the variance about z";

  sensor_msgs::Imu written;
  ASSERT_TRUE(to_ros_imu(imu, &written).ok());
  EXPECT_EQ(written.header.stamp, ros.header.stamp);
  EXPECT_EQ(written.angular_velocity.z, 0.45);
  EXPECT_EQ(written.angular_velocity_covariance[0], 3e-5);
  EXPECT_EQ(written.angular_velocity_covariance[8], 3e-5);
  EXPECT_EQ(written.angular_velocity_covariance[1], 0.0);
  EXPECT_EQ(written.orientation_covariance[0], -1) << "a gyro has no orientation (REP 145)";
  EXPECT_EQ(written.linear_acceleration_covariance[0], -1);
  msg::Imu again;
  ASSERT_TRUE(from_ros_imu(written, "/imu/data", &again).ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(again, imu)) << again.DebugString();
  imu.set_angular_velocity_variance(0);  // unknown: ROS's zeros
  ASSERT_TRUE(to_ros_imu(imu, &written).ok());
  EXPECT_EQ(written.angular_velocity_covariance[8], 0.0);

  ros.angular_velocity_covariance[0] = -1;
  Status s = from_ros_imu(ros, "/imu/data", &imu);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/imu/data: the IMU message has no angular velocity"), std::string::npos) << s.message();
  ros.angular_velocity_covariance[0] = 0;
  ros.angular_velocity.z = std::nan("");
  s = from_ros_imu(ros, "/imu/data", &imu);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/imu/data: angular velocity has a non-finite value"), std::string::npos) << s.message();
  ros.angular_velocity.z = 0;
  ros.angular_velocity_covariance[8] = -1e-3;
  s = from_ros_imu(ros, "/imu/data", &imu);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/imu/data: angular velocity variance about z is -0.001"), std::string::npos)
      << s.message();
  msg::Imu nan;
  nan.mutable_angular_velocity()->set_z(std::nan(""));
  EXPECT_FALSE(to_ros_imu(nan, &written).ok());
}

TEST(RosMessages, TfPicksTheChildFrame) {
  tf2_msgs::TFMessage tf;
  msg::Pose camera = pose(0.3, 0.0, 0.5, 0.1, 5);
  camera.mutable_header()->set_frame_id("base_link");
  camera.set_child_frame_id("zed_left");
  msg::Pose box = pose(3.0, 0.2, 0.18, 0.4, 5);
  box.mutable_header()->set_frame_id("world");
  box.set_child_frame_id("box");
  ASSERT_TRUE(append_ros_transform(camera, &tf).ok());
  ASSERT_TRUE(append_ros_transform(box, &tf).ok());
  ASSERT_EQ(tf.transforms.size(), 2u);

  msg::Pose out;
  bool found = false;
  ASSERT_TRUE(from_ros_tf(tf, "box", "", "/tf", &out, &found).ok());
  ASSERT_TRUE(found);
  expect_same_pose(out, box);
  ASSERT_TRUE(from_ros_tf(tf, "zed_left", "base_link", "/tf", &out, &found).ok());
  ASSERT_TRUE(found);
  expect_same_pose(out, camera);
  ASSERT_TRUE(from_ros_tf(tf, "zed_left", "world", "/tf", &out, &found).ok());
  EXPECT_FALSE(found);  // the right child, another parent
  ASSERT_TRUE(from_ros_tf(tf, "husky", "", "/tf", &out, &found).ok());
  EXPECT_FALSE(found);

  tf.transforms[1].child_frame_id = "/box";  // older bags write a leading slash
  ASSERT_TRUE(from_ros_tf(tf, "box", "world", "/tf", &out, &found).ok());
  EXPECT_TRUE(found);
  tf.transforms[1].transform.rotation.w = 3;
  EXPECT_FALSE(from_ros_tf(tf, "box", "", "/tf", &out, &found).ok());
}

TEST(RosMessages, TwistIsTheDifferentialDriveCommand) {
  msg::Control control;
  control.set_v(0.35);
  control.set_w(-0.12);
  geometry_msgs::Twist twist;
  ASSERT_TRUE(to_ros_twist(control, &twist).ok());
  EXPECT_EQ(twist.linear.x, 0.35);
  EXPECT_EQ(twist.angular.z, -0.12);
  EXPECT_EQ(twist.linear.y, 0.0);
  msg::Control back;
  ASSERT_TRUE(from_ros_twist(twist, 123, "/cmd_vel", &back).ok());
  EXPECT_EQ(back.v(), 0.35);
  EXPECT_EQ(back.w(), -0.12);
  EXPECT_EQ(back.header().stamp_ns(), 123);
  EXPECT_FALSE(back.final());
  twist.linear.x = std::nan("");
  const Status s = from_ros_twist(twist, 123, "/cmd_vel", &back);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/cmd_vel: twist has a non-finite value"), std::string::npos) << s.message();
  control.set_w(std::nan(""));
  EXPECT_FALSE(to_ros_twist(control, &twist).ok());
}

}  // namespace
}  // namespace pushflow::ros_messages
