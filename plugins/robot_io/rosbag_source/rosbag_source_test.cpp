#include "rosbag_source_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <ros_messages/ros_messages.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace pushflow::rosbag_source {
namespace {

using testing::FakeProcessContext;

std::string temp_bag(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "pushflow_tests";
  std::filesystem::create_directories(dir);
  return (dir / (name + "_" + std::to_string(::getpid()) + ".bag")).string();
}

ros::Time at(int64_t ns) { return ros::Time().fromNSec(static_cast<uint64_t>(ns)); }

geometry_msgs::PoseStamped ros_pose(int64_t ns, double x) {
  geometry_msgs::PoseStamped p;
  p.header.stamp = at(ns);
  p.header.frame_id = "W";
  p.pose.position.x = x;
  p.pose.orientation.w = 1;
  return p;
}

sensor_msgs::CameraInfo ros_camera(int64_t ns) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = at(ns);
  info.header.frame_id = "C";
  info.width = 4;
  info.height = 2;
  info.K = {3.0, 0, 2.0, 0, 3.0, 1.0, 0, 0, 1};
  return info;
}

sensor_msgs::Image ros_image(int64_t ns, uint8_t value) {
  sensor_msgs::Image image;
  image.header.stamp = at(ns);
  image.header.frame_id = "C";
  image.width = 4;
  image.height = 2;
  image.encoding = "bgr8";
  image.step = 12;
  image.data.assign(24, value);
  image.data[0] = 200;  // B of the first pixel
  return image;
}

tf2_msgs::TFMessage camera_tf(int64_t ns) {
  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped t;
  t.header.stamp = at(ns);
  t.header.frame_id = "R";
  t.child_frame_id = "C";
  t.transform.translation.z = 0.7;
  t.transform.rotation.w = 1;
  tf.transforms.push_back(t);
  return tf;
}

// A small bag as a robot (or the recorder) writes it: 10 Hz poses, 5 Hz images with their camera info, commands.
// offset_ns moves every time (a robot's bag is stamped since 1970).
std::string write_bag(const std::string& name, int64_t offset_ns = 0) {
  const std::string path = temp_bag(name);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.write("/tf_static", at(offset_ns + 1), camera_tf(offset_ns + 1));
  for (int i = 0; i < 10; ++i) {
    const int64_t t = offset_ns + 1 + i * 100'000'000;
    bag.write("/mocap/robot", at(t), ros_pose(t, 0.1 * i));
    if (i % 2 == 0) {
      bag.write("/camera/camera_info", at(t), ros_camera(t));
      // An image arrives 20 ms after it was taken: bag time later than its stamp.
      bag.write("/camera/image", at(t + 20'000'000), ros_image(t, static_cast<uint8_t>(i)));
    }
    geometry_msgs::Twist twist;
    twist.linear.x = 0.5;
    twist.angular.z = 0.01 * i;
    bag.write("/cmd_vel", at(t + 5'000'000), twist);
  }
  return path;
}

TEST(RosbagSource, IsASourceWithOnePortPerKindOfMessage) {
  RosbagSourceNode node;
  EXPECT_TRUE(node.contract().is_source);
  for (const char* port : {"image", "depth", "camera_info", "robot_pose", "object_pose", "estimate", "prediction",
                           "odometry", "cmd_vel"})
    EXPECT_NE(node.contract().find_output(port), nullptr) << port;
  EXPECT_TRUE(node.contract().find_param("bag_path")->required);
}

TEST(RosbagSource, PlaysTopicsAtTheirBagTimesWithTheirStamps) {
  const std::string path = write_bag("source_play");
  RosbagSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("bag_path", path);
  ctx.set_param("image_topic", std::string("/camera/image"));
  ctx.set_param("camera_info_topic", std::string("/camera/camera_info"));
  ctx.set_param("robot_pose_topic", std::string("/mocap/robot"));
  ctx.set_param("cmd_vel_topic", std::string("/cmd_vel"));
  const Status opened = node.open(ctx);
  ASSERT_TRUE(opened.ok()) << opened.message();
  ASSERT_TRUE(ctx.run_source(node, 2'000'000'000).ok());
  EXPECT_FALSE(ctx.next_tick_ns());  // the bag is played out

  const auto poses = ctx.outputs<msg::Pose>("robot_pose");
  ASSERT_EQ(poses.size(), 10u);
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].first, 1 + static_cast<int64_t>(i) * 100'000'000);
    EXPECT_EQ(poses[i].second->header().stamp_ns(), poses[i].first);
    EXPECT_EQ(poses[i].second->child_frame_id(), "R");
    EXPECT_NEAR(poses[i].second->position().x(), 0.1 * static_cast<double>(i), 1e-12);
  }
  const auto images = ctx.outputs<ImageFrame>("image");
  ASSERT_EQ(images.size(), 5u);
  EXPECT_EQ(images[1].first, 200'000'001);  // the image's stamp, not the later bag time
  const ImageFrame& frame = *images[1].second;
  ASSERT_EQ(frame.pixels.type(), CV_8UC3);
  EXPECT_EQ(frame.pixels.at<cv::Vec3b>(0, 0), cv::Vec3b(2, 2, 200));  // bgr8 read as RGB
  EXPECT_EQ(frame.camera.fx(), 3.0);
  EXPECT_EQ(frame.camera.width(), 4u);
  EXPECT_EQ(frame.camera.t_r_c().position().z(), 0.7);  // from /tf_static
  EXPECT_EQ(frame.camera.t_r_c().header().frame_id(), "R");
  EXPECT_EQ(frame.camera.t_r_c().child_frame_id(), "C");
  EXPECT_EQ(ctx.outputs<msg::CameraInfo>("camera_info").size(), 5u);
  const auto commands = ctx.outputs<msg::Control>("cmd_vel");
  ASSERT_EQ(commands.size(), 10u);
  EXPECT_EQ(commands[3].first, 1 + 300'000'000 + 5'000'000);  // a Twist has no stamp: its bag time
  EXPECT_EQ(commands[3].second->v(), 0.5);
  EXPECT_NEAR(commands[3].second->w(), 0.03, 1e-12);
  EXPECT_TRUE(ctx.outputs<msg::Pose>("object_pose").empty());
  ASSERT_TRUE(node.close(ctx).ok());
  std::filesystem::remove(path);
}

TEST(RosbagSource, T_M_OMovesTheMarkersPoseToTheBoxModelsFrame) {
  const std::string path = write_bag("source_marker_offset");
  // The topic's poses as they are, then with T_M_O (90 degrees about z and an offset).
  std::vector<std::vector<double>> offsets = {{}, {0.1, 0.2, -0.3, std::cos(M_PI / 4), 0, 0, std::sin(M_PI / 4)}};
  std::vector<std::vector<std::pair<int64_t, Eigen::Isometry3d>>> played;
  for (const auto& offset : offsets) {
    RosbagSourceNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("bag_path", path);
    ctx.set_param("object_pose_topic", std::string("/mocap/robot"));
    ctx.set_param("T_M_O", offset);
    const Status opened = node.open(ctx);
    ASSERT_TRUE(opened.ok()) << opened.message();
    ASSERT_TRUE(ctx.run_source(node, 2'000'000'000).ok());
    played.emplace_back();
    for (const auto& [stamp, pose] : ctx.outputs<msg::Pose>("object_pose"))
      played.back().emplace_back(stamp, pose_from_msg(*pose));
    ASSERT_TRUE(node.close(ctx).ok());
  }
  ASSERT_EQ(played[0].size(), 10u);
  ASSERT_EQ(played[1].size(), 10u);
  Eigen::Isometry3d T_M_O = Eigen::Isometry3d::Identity();
  T_M_O.translation() = Eigen::Vector3d(0.1, 0.2, -0.3);
  T_M_O.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (size_t i = 0; i < played[0].size(); ++i) {
    EXPECT_EQ(played[1][i].first, played[0][i].first);
    EXPECT_TRUE(played[1][i].second.isApprox(played[0][i].second * T_M_O, 1e-12)) << i;
  }

  RosbagSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("bag_path", path);
  ctx.set_param("T_M_O", std::vector<double>{0.1, 0.2, -0.3});
  const Status s = node.open(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("parameter T_M_O needs 7 numbers (x, y, z, qw, qx, qy, qz), it has 3"), std::string::npos)
      << s.message();
}

TEST(RosbagSource, ARobotsBagStartsTheGraphClockAtItsFirstMessage) {
  const int64_t epoch = int64_t{1'700'000'000} * 1'000'000'000;
  const std::string path = write_bag("source_epoch", epoch);
  for (const std::string origin : {"auto", "bag_start", "recorded"}) {
    SCOPED_TRACE(origin);
    RosbagSourceNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("bag_path", path);
    ctx.set_param("robot_pose_topic", std::string("/mocap/robot"));
    ctx.set_param("time_origin", origin);
    ASSERT_TRUE(node.open(ctx).ok());
    ASSERT_TRUE(ctx.run_source(node, 2'000'000'000).ok());
    const auto poses = ctx.outputs<msg::Pose>("robot_pose");
    if (origin == "recorded") {
      EXPECT_TRUE(poses.empty());  // the first is due in 2023
      EXPECT_EQ(*ctx.next_tick_ns(), epoch + 1);
    } else {
      ASSERT_EQ(poses.size(), 10u);
      EXPECT_EQ(poses[0].first, 0);
      EXPECT_EQ(poses[9].first, 900'000'000);
    }
  }
  std::filesystem::remove(path);
}

Status open_with(const std::string& path, const std::string& param, const std::string& topic) {
  RosbagSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("bag_path", path);
  ctx.set_param(param, topic);
  return node.open(ctx);
}

TEST(RosbagSource, MissingTopicsAndWrongTypesAreNamedAtOpen) {
  const std::string path = write_bag("source_errors");
  Status s = open_with(path, "robot_pose_topic", "/mocap/box");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bag '" + path + "' has no topic '/mocap/box' (output robot_pose); its topics: "
                             "/camera/camera_info (sensor_msgs/CameraInfo), /camera/image (sensor_msgs/Image), "
                             "/cmd_vel (geometry_msgs/Twist)"),
            std::string::npos)
      << s.message();
  s = open_with(path, "cmd_vel_topic", "/mocap/robot");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("topic '/mocap/robot' (output cmd_vel) is geometry_msgs/PoseStamped, expected "
                             "geometry_msgs/Twist"),
            std::string::npos)
      << s.message();
  s = open_with(path, "object_pose_topic", "/camera/image");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("is sensor_msgs/Image, expected geometry_msgs/PoseStamped or nav_msgs/Odometry"),
            std::string::npos)
      << s.message();
  s = open_with(path, "image_topic", "/camera/image");  // no camera_info_topic: no K
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("image and depth need camera_info_topic"), std::string::npos) << s.message();
  s = open_with(path, "tf_topic", "/tf");  // no topic at all
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no topic to play"), std::string::npos) << s.message();
  {
    RosbagSourceNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("bag_path", path);
    ctx.set_param("image_topic", std::string("/camera/image"));
    ctx.set_param("camera_info_topic", std::string("/camera/camera_info"));
    ctx.set_param("tf_topic", std::string("/tf"));
    s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("has no topic '/tf' to read the camera pose T_R_C (frame 'C') from"),
              std::string::npos)
        << s.message();
    ctx.set_param("T_R_C", std::vector<double>{0, 0, 0.5, 1, 0, 0, 0});  // given instead
    s = node.open(ctx);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  std::filesystem::remove(path);
}

TEST(RosbagSource, FilesThatAreNotWholeBagsAreErrorsAtOpen) {
  const std::string path = write_bag("source_whole");
  const std::string truncated = temp_bag("source_truncated");
  const std::string text = temp_bag("source_text");
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::ofstream(text) << "not a bag\n";
  }
  for (const std::string& bad : {truncated, text}) {
    const Status s = open_with(bad, "robot_pose_topic", "/mocap/robot");
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("bag '" + bad + "' cannot be read, it is not a ROS 1 bag or it is cut short: "),
              std::string::npos)
        << s.message();
  }
  const Status missing = open_with(temp_bag("source_missing"), "robot_pose_topic", "/mocap/robot");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("does not exist"), std::string::npos) << missing.message();
  for (const std::string& p : {path, truncated, text}) std::filesystem::remove(p);
}

TEST(RosbagSource, ABadMessageIsReportedAndTheBagPlaysOn) {
  const std::string path = temp_bag("source_bad_message");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/mocap/robot", at(10), ros_pose(10, 1.0));
    geometry_msgs::PoseStamped broken = ros_pose(20, 2.0);
    broken.pose.orientation.w = 0;  // not a rotation
    bag.write("/mocap/robot", at(20), broken);
    bag.write("/mocap/robot", at(30), ros_pose(30, 3.0));
  }
  RosbagSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("bag_path", path);
  ctx.set_param("robot_pose_topic", std::string("/mocap/robot"));
  ASSERT_TRUE(node.open(ctx).ok());
  Status s = ctx.run_source(node, 1000);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("topic '/mocap/robot' (W->R) is not a rotation"), std::string::npos) << s.message();
  ASSERT_TRUE(ctx.next_tick_ns());
  s = ctx.run_source(node, 1000);
  ASSERT_TRUE(s.ok()) << s.message();
  const auto poses = ctx.outputs<msg::Pose>("robot_pose");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].first, 30);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushflow::rosbag_source
