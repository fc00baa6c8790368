// trajectory_plot node: the top-down picture written at close (its extent, the goal, the robot's path), one camera
// frame in n saved while running (each image counted once), and parameter errors at open.

#include "trajectory_plot_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::trajectory_plot {
namespace {

namespace fs = std::filesystem;
using testing::FakeProcessContext;

// A folder of its own per test and process (ctest runs the tests of a binary in parallel processes).
fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("trajectory_plot_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

msg::Pose pose_at(double x, double y, int64_t stamp_ns) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, 0.0;
  return pose_to_msg(T, stamp_ns, "W", "R");
}

// 2 s of a straight push along +x at 0.5 m/s, poses at 100 Hz, a new image every 10th pose (10 Hz, 20 images).
void run_push(TrajectoryPlotNode& node, FakeProcessContext& ctx) {
  ImageFrame frame;
  frame.pixels = cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  for (int k = 0; k <= 200; ++k) {
    const int64_t t = k * 10'000'000;
    const double x = 0.005 * k;
    ctx.set_stamp_ns(t);
    ctx.set_input("robot_pose", pose_at(x, 0.0, t), t);
    ctx.set_input("object_pose", pose_at(x + 0.66, 0.0, t), t);
    if (k % 10 == 0 && k < 200) ctx.set_input("image", frame, t);  // held in between: counted once
    ASSERT_TRUE(ctx.fire(node).ok());
  }
}

// One whole push through a node writing into `dir`, with these parameters set.
void push_into(const fs::path& dir, const std::vector<std::pair<std::string, ParamValue>>& params = {}) {
  TrajectoryPlotNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("out_dir", dir.string());
  for (const auto& [name, value] : params) ctx.set_param(name, value);
  ASSERT_TRUE(node.open(ctx).ok());
  run_push(node, ctx);
  ASSERT_TRUE(node.close(ctx).ok());
}

TEST(TrajectoryPlotNode, TheRobotDrivesItAndTheRestIsSampled) {
  TrajectoryPlotNode node;
  const NodeContract& c = node.contract();
  EXPECT_EQ(c.find_input("robot_pose")->wiring.policy, InputPolicy::kExact);
  EXPECT_EQ(c.find_input("object_pose")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_TRUE(c.find_input("object_pose")->required);
  EXPECT_EQ(c.find_input("image")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_FALSE(c.find_input("image")->required);
}

TEST(TrajectoryPlotNode, DrawsThePushFromAboveAndSavesOneFrameInN) {
  const fs::path dir = fresh_dir("draws");
  push_into(dir);

  // 20 images, one in 5 saved.
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.png", i);
    EXPECT_TRUE(fs::exists(dir / "frames" / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_0004.png"));

  // The picture spans the paths and the goal (5, 0) with a margin of 1 m + the success radius, at 120 px/m:
  // x from -2 to 7 m, y from -2 to 2 m.
  const cv::Mat img = cv::imread((dir / "trajectory.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 9 * 120);
  EXPECT_EQ(img.rows, 4 * 120);
  const auto bgr_at = [&img](double x, double y) {
    return img.at<cv::Vec3b>(static_cast<int>((2.0 - y) * 120), static_cast<int>((x + 2.0) * 120));
  };
  const cv::Vec3b goal = bgr_at(5.0, 0.0), robot = bgr_at(0.2, 0.0), empty = bgr_at(3.5, 1.5);
  EXPECT_EQ(goal, cv::Vec3b(60, 160, 60)) << "the goal marker";
  EXPECT_NEAR(robot[0], 200, 30) << "the robot's path";
  EXPECT_NEAR(robot[2], 30, 30) << "the robot's path";
  EXPECT_EQ(empty, cv::Vec3b(255, 255, 255));
  fs::remove_all(dir);
}

TEST(TrajectoryPlotNode, SavesNoFramesWhenToldNot) {
  const fs::path dir = fresh_dir("no_frames");
  push_into(dir, {{"save_every_n_images", int64_t{0}}});
  EXPECT_TRUE(fs::is_empty(dir / "frames"));
  EXPECT_TRUE(fs::exists(dir / "trajectory.png"));
  fs::remove_all(dir);
}

TEST(TrajectoryPlotNode, WritesThePathsAsCsvWhenAsked) {
  const fs::path dir = fresh_dir("csv");
  push_into(dir, {{"csv", true}});
  std::ifstream in(dir / "trajectory.csv");
  std::string header, line, last;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header, "t_s,robot_x_m,robot_y_m,robot_theta_rad,box_x_m,box_y_m,box_theta_rad");
  int rows = 0;
  while (std::getline(in, line)) ++rows, last = line;
  EXPECT_EQ(rows, 21);  // 2 s sampled every 0.1 s, both ends
  EXPECT_EQ(last, "2.000,1.0000,0.0000,0.0000,1.6600,0.0000,0.0000");
  fs::remove_all(dir);
}

TEST(TrajectoryPlotNode, WritesNoCsvByDefault) {
  const fs::path dir = fresh_dir("no_csv");
  push_into(dir);
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));
  fs::remove_all(dir);
}

TEST(TrajectoryPlotNode, BadParametersFailOpenNamingThem) {
  const fs::path dir = fresh_dir("bad");
  {
    // The goal is two numbers: another count never reaches the node (the runtime refuses it, naming the
    // parameter), and the test double refuses it too.
    TrajectoryPlotNode node;
    EXPECT_EQ(node.contract().find_param("goal")->type, ParamType::kVector2);
    FakeProcessContext ctx(node);
    EXPECT_THROW(ctx.set_param("goal", std::vector<double>{1.0}), std::invalid_argument);
  }
  {
    fs::create_directories(dir);
    std::ofstream(dir / "a_file") << "not a folder";
    TrajectoryPlotNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("out_dir", (dir / "a_file").string());
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("out_dir"), std::string::npos) << s.message();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pushflow::trajectory_plot
