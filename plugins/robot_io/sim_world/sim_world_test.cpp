// sim_world node: contract, publishing rates and stamps, world time = graph time, commands (good, malformed,
// missing), episode events and stop requests, render randomisation (RGB only, seeded), parameter and asset errors.
// Driven by the SDK's FakeProcessContext, whose run_source plays the executor's part for a source (tick at 0, then
// at each scheduled time).

#include "sim_world_node.h"

#include <pushflow/assets.h>
#include <pushflow/testing/fake_process_context.h>

#include <sim/push_world.h>
#include <sim/seeded_random.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::sim_world {
namespace {

using testing::FakeProcessContext;

// The latest velocity command, as the executor hands a source the latest packet that arrived on an input.
void set_command(FakeProcessContext& ctx, double v, double w, int64_t stamp_ns, bool final = false) {
  msg::Control c;
  c.set_v(v);
  c.set_w(w);
  c.set_final(final);
  ctx.set_input("cmd_vel", c, stamp_ns);
}

constexpr int64_t kSecond = 1'000'000'000;

TEST(SimWorldNode, ContractIsASourceWithTheSharedPorts) {
  SimWorldNode node;
  const NodeContract& c = node.contract();
  EXPECT_TRUE(c.is_source);
  ASSERT_NE(c.find_input("cmd_vel"), nullptr);
  EXPECT_EQ(c.find_input("cmd_vel")->type.name, "pushflow.msg.Control");
  const std::map<std::string, std::string> outputs = {
      {"image", "pushflow.ImageFrame"},          {"depth", "pushflow.ImageFrame"},
      {"mask", "pushflow.ImageFrame"},           {"robot_pose", "pushflow.msg.Pose"},
      {"robot_state", "pushflow.msg.RobotState"}, {"object_pose_gt", "pushflow.msg.Pose"},
      {"object_state_gt", "pushflow.msg.ObjectState"}, {"camera_info", "pushflow.msg.CameraInfo"},
      {"episode", "pushflow.msg.EpisodeEvent"},     {"goal", "pushflow.msg.Pose"},
      {"goal_odom", "pushflow.msg.Pose"},           {"odometry", "pushflow.msg.Odometry"},
      {"imu", "pushflow.msg.Imu"},                {"object_marker_pose", "pushflow.msg.Pose"}};
  for (const auto& [name, type] : outputs) {
    ASSERT_NE(c.find_output(name), nullptr) << name;
    EXPECT_EQ(c.find_output(name)->type.name, type) << name;
  }
  EXPECT_EQ(c.outputs.size(), outputs.size());
  for (const ParamSpec& p : c.params) EXPECT_FALSE(p.doc.empty()) << p.name;
}

// Odometry and gyro: at their rates, in the odometry frame that starts at the robot's start pose, drifting from the
// truth by what the error model allows; off by default, so graphs that do not read them keep their ticks.
TEST(SimWorldNode, OdometryAndGyroStartAtTheRobotAndFollowItWithTheirErrors) {
  {
    SimWorldNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("camera_hz", 0.0);
    ASSERT_TRUE(node.open(ctx).ok());
    ASSERT_TRUE(ctx.run_source(node, kSecond / 10).ok());
    EXPECT_TRUE(ctx.outputs<msg::Odometry>("odometry").empty());
    EXPECT_TRUE(ctx.outputs<msg::Imu>("imu").empty());
    EXPECT_TRUE(ctx.outputs<msg::Pose>("goal_odom").empty());
  }
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("odometry_hz", 50.0);
  ctx.set_param("imu_hz", 100.0);
  ctx.set_param("goal", std::vector<double>{4.0, 2.0});
  ASSERT_TRUE(node.open(ctx).ok());
  for (int64_t t = 0; t < 3 * kSecond; t += kSecond / 10) {  // a command every 0.1 s, as mppi sends them
    set_command(ctx, 0.5, 0.1, t);
    ASSERT_TRUE(ctx.run_source(node, t + kSecond / 10 - 1).ok());
  }
  ASSERT_TRUE(ctx.run_source(node, 3 * kSecond).ok());
  const auto odometry = ctx.outputs<msg::Odometry>("odometry");
  const auto imu = ctx.outputs<msg::Imu>("imu");
  ASSERT_EQ(odometry.size(), 151u);  // 0 .. 3 s at 50 Hz
  ASSERT_EQ(imu.size(), 301u);
  EXPECT_EQ(odometry[1].first, kSecond / 50);
  const msg::Odometry& first = *odometry.front().second;
  EXPECT_EQ(first.header().frame_id(), "odom");
  EXPECT_EQ(first.child_frame_id(), "R");
  EXPECT_EQ(first.x(), 0.0);
  EXPECT_EQ(first.theta(), 0.0);
  ASSERT_EQ(first.twist_covariance_size(), 4);
  EXPECT_GT(first.twist_covariance(0), 0.0);
  // The truth at the end, in the odometry frame (the robot's first pose).
  const auto poses = ctx.outputs<msg::Pose>("robot_pose");
  const Eigen::Isometry3d T_W_odom = pose_from_msg(*poses.front().second);
  const Eigen::Isometry3d T_odom_R = T_W_odom.inverse() * pose_from_msg(*poses.back().second);
  const msg::Odometry& last = *odometry.back().second;
  EXPECT_GT(T_odom_R.translation().x(), 1.0);  // it pushed the box about 1.2 m
  // 0.5% scale errors, a 5% track error and slip: a few centimetres and a degree or two after 1.3 m.
  EXPECT_NEAR(last.x(), T_odom_R.translation().x(), 0.05);
  EXPECT_NEAR(last.y(), T_odom_R.translation().y(), 0.05);
  const double true_yaw = std::atan2(T_odom_R.linear()(1, 0), T_odom_R.linear()(0, 0));
  EXPECT_NEAR(last.theta(), true_yaw, 0.05);
  EXPECT_NE(last.x(), T_odom_R.translation().x());  // it has errors
  double mean_rate = 0;
  for (const auto& [stamp, reading] : imu) mean_rate += reading->angular_velocity().z() / imu.size();
  EXPECT_NEAR(mean_rate, true_yaw / 3.0, 0.02);
  // With the error model off, the odometry is the truth (to the sideways slip the wheels do not see).
  {
    SimWorldNode exact;
    FakeProcessContext exact_ctx(exact);
    exact_ctx.set_param("camera_hz", 0.0);
    exact_ctx.set_param("odometry_hz", 50.0);
    exact_ctx.set_param("odometry_errors", false);
    exact_ctx.set_param("goal", std::vector<double>{4.0, 2.0});
    ASSERT_TRUE(exact.open(exact_ctx).ok());
    for (int64_t t = 0; t < 3 * kSecond; t += kSecond / 10) {
      set_command(exact_ctx, 0.5, 0.1, t);
      ASSERT_TRUE(exact_ctx.run_source(exact, t + kSecond / 10 - 1).ok());
    }
    ASSERT_TRUE(exact_ctx.run_source(exact, 3 * kSecond).ok());  // both streams have a sample at 3 s
    const msg::Odometry& end = *exact_ctx.outputs<msg::Odometry>("odometry").back().second;
    const auto exact_poses = exact_ctx.outputs<msg::Pose>("robot_pose");
    const Eigen::Isometry3d T_odom_end =
        pose_from_msg(*exact_poses.front().second).inverse() * pose_from_msg(*exact_poses.back().second);
    EXPECT_NEAR(end.x(), T_odom_end.translation().x(), 0.005);
    EXPECT_NEAR(end.y(), T_odom_end.translation().y(), 0.005);
    EXPECT_NEAR(end.theta(), std::atan2(T_odom_end.linear()(1, 0), T_odom_end.linear()(0, 0)), 1e-3);
    EXPECT_EQ(end.twist_covariance_size(), 0);  // no noise, no noise model
  }
  // The goal in the odometry frame is the world's goal seen from the robot's start pose.
  const auto goal_odom = ctx.outputs<msg::Pose>("goal_odom");
  ASSERT_EQ(goal_odom.size(), 1u);
  EXPECT_EQ(goal_odom[0].second->header().frame_id(), "odom");
  const Eigen::Vector3d expected_goal = T_W_odom.inverse() * Eigen::Vector3d(4.0, 2.0, 0.0);
  EXPECT_NEAR(goal_odom[0].second->position().x(), expected_goal.x(), 1e-9);
  EXPECT_NEAR(goal_odom[0].second->position().y(), expected_goal.y(), 1e-9);
}

TEST(SimWorldNode, PublishesAtItsRatesStampedWithGraphTime) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("render_depth", true);
  ctx.set_param("render_mask", true);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, kSecond / 2).ok());
  ASSERT_TRUE(ctx.next_tick_ns().has_value()) << "the source must keep scheduling ticks";
  EXPECT_EQ(*ctx.next_tick_ns(), std::llround(61 * 1e9 / 120));
  const auto poses = ctx.outputs<msg::Pose>("robot_pose");
  ASSERT_EQ(poses.size(), 61u);  // 0 .. 0.5 s at 120 Hz
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(poses[k].first, std::llround(k * 1e9 / 120)) << k;
    EXPECT_EQ(poses[k].second->header().stamp_ns(), poses[k].first);
  }
  const auto images = ctx.outputs<ImageFrame>("image");
  ASSERT_EQ(images.size(), 8u);  // 0 .. 0.5 s at 15 Hz
  EXPECT_EQ(images[1].first, 66'666'667);
  const ImageFrame& frame = *images[0].second;
  EXPECT_EQ(frame.pixels.type(), CV_8UC3);
  EXPECT_EQ(frame.pixels.cols, 640);
  EXPECT_NEAR(frame.camera.fx(), 260.8335, 1e-3);
  EXPECT_DOUBLE_EQ(frame.camera.cx(), 319.5);  // (width - 1) / 2: pixel centres count from 0
  EXPECT_DOUBLE_EQ(frame.camera.cy(), 179.5);
  EXPECT_EQ(frame.camera.t_r_c().child_frame_id(), "C");
  EXPECT_EQ(ctx.outputs<ImageFrame>("depth")[0].second->pixels.type(), CV_32FC1);
  EXPECT_GT(cv::countNonZero(ctx.outputs<ImageFrame>("mask")[0].second->pixels), 1000);
  EXPECT_EQ(ctx.outputs<msg::CameraInfo>("camera_info").size(), 1u);
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].second->kind(), msg::EpisodeEvent::START);
  EXPECT_EQ(ctx.outputs<msg::ObjectState>("object_state_gt").size(), 61u);
  ASSERT_TRUE(node.close(ctx).ok());
}

// Each frame carries the camera's world pose at its time, T_W_C = T_W_R T_R_C with the robot pose published at that
// tick; the trial's goal goes out once at its start.
TEST(SimWorldNode, FramesCarryTheCameraPoseAndTheGoalGoesOutAtTheStart) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("goal", std::vector<double>{4.0, 2.0});
  ASSERT_TRUE(node.open(ctx).ok());
  set_command(ctx, 0.5, 0.3, 0);
  ASSERT_TRUE(ctx.run_source(node, kSecond).ok());
  const auto images = ctx.outputs<ImageFrame>("image");
  ASSERT_GE(images.size(), 15u);
  std::map<int64_t, const msg::Pose*> robot_at;
  for (const auto& [stamp, pose] : ctx.outputs<msg::Pose>("robot_pose")) robot_at[stamp] = pose;
  for (const auto& [stamp, frame] : images) {
    ASSERT_TRUE(frame->camera.has_t_w_c()) << stamp;
    ASSERT_EQ(robot_at.count(stamp), 1u) << "camera ticks are pose ticks at 15 and 120 Hz";
    Eigen::Isometry3d T_W_C, T_R_C;
    ASSERT_TRUE(camera_pose_from_msg(frame->camera, &T_W_C).ok());
    ASSERT_TRUE(pose_from_msg(frame->camera.t_r_c(), "T_R_C", &T_R_C).ok());
    EXPECT_TRUE(T_W_C.isApprox(pose_from_msg(*robot_at[stamp]) * T_R_C, 1e-12)) << stamp;
    EXPECT_EQ(frame->camera.t_w_c().header().stamp_ns(), stamp);
  }
  const Eigen::Vector3d moved = pose_from_msg(images.back().second->camera.t_w_c()).translation() -
                                pose_from_msg(images.front().second->camera.t_w_c()).translation();
  EXPECT_GT(moved.norm(), 0.2);  // the camera moved with the robot
  const auto goals = ctx.outputs<msg::Pose>("goal");
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].first, 0);
  EXPECT_DOUBLE_EQ(goals[0].second->position().x(), 4.0);
  EXPECT_DOUBLE_EQ(goals[0].second->position().y(), 2.0);
  EXPECT_EQ(goals[0].second->header().frame_id(), "W");
}

// A mount error moves the camera the frames carry (T_R_C = nominal * error); the marker pose is the box's T_W_O T_O_M
// at every pose tick.
TEST(SimWorldNode, AMountErrorAndAMarkerOffsetAreWhatTheFramesAndTheMarkerPoseCarry) {
  const std::vector<double> error = {0.01, -0.012, 0.0125, 0.9998477, 0.01007615, 0.01007615, 0.01007615};
  const std::vector<double> T_O_M = {0.02, 0.02, -0.01, 0.99904822, 0.0087462, -0.0131193, 0.0406696};
  Eigen::Isometry3d nominal, mounted;
  for (bool with_error : {false, true}) {
    SimWorldNode node;
    FakeProcessContext ctx(node);
    if (with_error) {
      ctx.set_param("camera_mount_error", error);
      ctx.set_param("T_O_M", T_O_M);
    }
    ASSERT_TRUE(node.open(ctx).ok());
    ASSERT_TRUE(ctx.run_source(node, kSecond / 10).ok());
    const auto images = ctx.outputs<ImageFrame>("image");
    ASSERT_FALSE(images.empty());
    ASSERT_TRUE(pose_from_msg(images[0].second->camera.t_r_c(), "T_R_C", with_error ? &mounted : &nominal).ok());
    const auto truth = ctx.outputs<msg::Pose>("object_pose_gt");
    const auto markers = ctx.outputs<msg::Pose>("object_marker_pose");
    ASSERT_EQ(markers.size(), truth.size());
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
    if (with_error) {
      offset = Eigen::Translation3d(T_O_M[0], T_O_M[1], T_O_M[2]) *
               Eigen::Quaterniond(T_O_M[3], T_O_M[4], T_O_M[5], T_O_M[6]).normalized();
    }
    for (size_t k = 0; k < markers.size(); ++k) {
      EXPECT_EQ(markers[k].first, truth[k].first);
      EXPECT_TRUE(pose_from_msg(*markers[k].second).isApprox(pose_from_msg(*truth[k].second) * offset, 1e-9)) << k;
    }
  }
  const Eigen::Isometry3d expected =
      nominal * (Eigen::Translation3d(error[0], error[1], error[2]) *
                 Eigen::Quaterniond(error[3], error[4], error[5], error[6]).normalized());
  EXPECT_TRUE(mounted.isApprox(expected, 1e-6));
  SimWorldNode bad;
  FakeProcessContext ctx(bad);
  ctx.set_param("T_O_M", std::vector<double>{0, 0, 0, 2, 0, 0, 0});
  const Status refused = bad.open(ctx);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("parameter 'T_O_M' has a quaternion of norm 2"), std::string::npos)
      << refused.message();
}

// The node's world, fed the same commands, is the library's world at graph time: same seed mixing, same clock.
TEST(SimWorldNode, WorldTimeEqualsGraphTime) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("trial", int64_t{3});
  ASSERT_TRUE(node.open(ctx).ok());
  set_command(ctx, 0.5, 0.2, 0);
  ASSERT_TRUE(ctx.run_source(node, kSecond).ok());

  std::unique_ptr<sim::PushWorld> reference;
  ASSERT_TRUE(sim::PushWorld::create(sim::PushWorldConfig(), &reference).ok());
  reference->reset(sim::mix_seed(ctx.seed(), 3));
  reference->set_command(0.5, 0.2);  // taken at the first tick, t = 0
  reference->advance_to(kSecond);
  const auto states = ctx.outputs<msg::ObjectState>("object_state_gt");
  ASSERT_EQ(states.back().first, kSecond);
  EXPECT_EQ(states.back().second->x(), reference->object_state().x);
  EXPECT_EQ(states.back().second->theta(), reference->object_state().theta);
  EXPECT_EQ(ctx.outputs<msg::RobotState>("robot_state").back().second->y(), reference->robot_state().y);
}

// The declared range of physics_hz is the one the world opens with, both ends (not one the world refuses later).
TEST(SimWorldNode, PhysicsRateOpensAtBothEndsOfItsDeclaredRange) {
  const SimWorldNode contract_of;
  const ParamSpec* spec = nullptr;
  for (const ParamSpec& p : contract_of.contract().params)
    if (p.name == "physics_hz") spec = &p;
  ASSERT_NE(spec, nullptr);
  for (const double hz : {spec->range.min, spec->range.max}) {
    SimWorldNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("camera_hz", 0.0);
    ctx.set_param("pose_hz", 50.0);
    ctx.set_param("physics_hz", hz);
    const Status s = node.open(ctx);
    EXPECT_TRUE(s.ok()) << hz << " Hz: " << s.message();
  }
}

// A box texture that is no PNG, or a folder, is refused at open naming the file, before MuJoCo sees it.
TEST(SimWorldNode, AnUnreadableTextureIsRefusedNamingTheFile) {
  const std::string dir = ::testing::TempDir() + "/sim_world_bad_texture_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(pushflow::asset_path("obj_000001.ply"), dir + "/obj_000001.ply",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string texture = dir + "/box_texture.png";
  std::filesystem::remove_all(texture);
  std::ofstream(texture, std::ios::binary) << "\x89PNG\r\n\x1a\n but the rest is not an image";
  for (const bool folder : {false, true}) {
    if (folder) {
      std::filesystem::remove(texture);
      std::filesystem::create_directories(texture);
    }
    SimWorldNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("camera_hz", 0.0);
    ctx.set_param("assets_dir", dir);
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    const std::string why = folder ? ": is a folder, not a PNG image" : ": not a readable PNG image";
    EXPECT_NE(s.message().find(texture + why + " (box_texture.png of parameter assets_dir)"), std::string::npos)
        << s.message();
  }
}

// Parameters bound to the world's configuration reach it: limits and the initial yaw ranges (in radians).

TEST(SimWorldNode, LimitsAndYawRangesReachTheWorld) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("v_max_mps", 0.4);
  ctx.set_param("a_max_mps2", 1.0);
  ctx.set_param("robot_yaw_max_rad", 0.2);
  ctx.set_param("box_yaw_max_rad", 0.5);
  ctx.set_param("pushed_face", std::string("short"));
  ASSERT_TRUE(node.open(ctx).ok());
  set_command(ctx, 0.6, 0.0, 0);  // beyond v_max_mps: clamped
  const int64_t t_end = kSecond * 475 / 1000;  // a pose tick within the command timeout, after the 0.4 s ramp
  ASSERT_TRUE(ctx.run_source(node, t_end).ok());

  sim::PushWorldConfig config;
  config.robot.v_max_mps = 0.4;
  config.robot.a_max_mps2 = 1.0;
  config.randomization.robot_yaw_max_rad = 0.2;
  config.randomization.box_yaw_max_rad = 0.5;
  config.episode.pushed_face = sim::PushedFace::kShortFace;
  std::unique_ptr<sim::PushWorld> reference;
  ASSERT_TRUE(sim::PushWorld::create(config, &reference).ok());
  reference->reset(sim::mix_seed(ctx.seed(), 0));
  reference->set_command(0.6, 0.0);
  reference->advance_to(t_end);
  const msg::RobotState* robot = ctx.last_output<msg::RobotState>("robot_state");
  ASSERT_NE(robot, nullptr);
  EXPECT_NEAR(robot->v(), 0.4, 0.02);
  EXPECT_EQ(robot->theta(), reference->robot_state().theta);
  EXPECT_EQ(ctx.last_output<msg::ObjectState>("object_state_gt")->theta(), reference->object_state().theta);
}

TEST(SimWorldNode, MalformedCommandsNeverReachThePhysics) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ASSERT_TRUE(node.open(ctx).ok());
  set_command(ctx, std::nan(""), 0.0, 0);
  ASSERT_TRUE(ctx.run_source(node, kSecond / 10).ok());
  set_command(ctx, 0.3, INFINITY, kSecond / 10);
  ASSERT_TRUE(ctx.run_source(node, kSecond / 2).ok());
  const msg::RobotState* s = ctx.outputs<msg::RobotState>("robot_state").back().second;
  EXPECT_TRUE(std::isfinite(s->x()) && std::isfinite(s->v()));
  EXPECT_NEAR(s->v(), 0.0, 1e-6);  // rejected: the robot still has no command
  // Out of range: clamped to the 1 m/s limit.
  set_command(ctx, 7.0, 0.0, kSecond / 2);
  ASSERT_TRUE(ctx.run_source(node, kSecond / 2 + kSecond * 45 / 100).ok());  // within the command timeout
  EXPECT_NEAR(ctx.outputs<msg::RobotState>("robot_state").back().second->v(), 1.0, 0.02);
}

TEST(SimWorldNode, RobotStopsWhenCommandsStopArriving) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("cmd_timeout_s", 0.3);
  ASSERT_TRUE(node.open(ctx).ok());
  set_command(ctx, 0.6, 0.0, 0);  // one command, never repeated
  ASSERT_TRUE(ctx.run_source(node, kSecond / 4).ok());
  EXPECT_NEAR(ctx.outputs<msg::RobotState>("robot_state").back().second->v(), 0.6, 0.03);
  ASSERT_TRUE(ctx.run_source(node, kSecond).ok());
  EXPECT_NEAR(ctx.outputs<msg::RobotState>("robot_state").back().second->v(), 0.0, 1e-3);
}

TEST(SimWorldNode, EpisodeEndIsPublishedAndStopsTheGraph) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("timeout_s", 0.5);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, 2 * kSecond).ok());
  EXPECT_TRUE(ctx.stop_reason().has_value());
  EXPECT_NE(ctx.stop_reason()->find("timeout"), std::string::npos) << *ctx.stop_reason();
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].second->kind(), msg::EpisodeEvent::TIMEOUT);
  EXPECT_GE(events[1].first, kSecond / 2);
  EXPECT_LT(events[1].first, kSecond / 2 + kSecond / 100);
}

TEST(SimWorldNode, AFinalCommandEndsThePushAndItIsJudgedWhereTheBoxLies) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("goal", std::vector<double>{1.5, 0.0});
  ASSERT_TRUE(node.open(ctx).ok());
  set_command(ctx, 0.5, 0.0, 0);
  for (int i = 1; i < 20; ++i) {  // 2 s at 0.5 m/s, commands at 10 Hz
    ASSERT_TRUE(ctx.run_source(node, i * kSecond / 10).ok());
    set_command(ctx, 0.5, 0.0, i * kSecond / 10);
  }
  set_command(ctx, 0.0, 0.0, 2 * kSecond, /*final=*/true);
  ASSERT_TRUE(ctx.run_source(node, 3 * kSecond).ok());
  EXPECT_TRUE(ctx.stop_reason().has_value());
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].second->kind(), msg::EpisodeEvent::SUCCESS) << events[1].second->detail();
  EXPECT_NE(events[1].second->detail().find("the controller ended the push"), std::string::npos);
  EXPECT_LT(events[1].first, 2 * kSecond + kSecond / 2);  // once the base has ramped down, not at the timeout
}

TEST(SimWorldNode, SeveralEpisodesRunBackToBack) {
  SimWorldNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("timeout_s", 0.2);
  ctx.set_param("episodes", int64_t{3});
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, 2 * kSecond).ok());
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 6u);
  for (size_t i = 0; i < events.size(); ++i)
    EXPECT_EQ(events[i].second->kind(), i % 2 == 0 ? msg::EpisodeEvent::START : msg::EpisodeEvent::TIMEOUT) << i;
  EXPECT_NE(events[0].second->detail(), events[2].second->detail());  // different trials
  EXPECT_TRUE(ctx.stop_reason().has_value());
}

// The randomisation the dataset graph uses (graphs/make_dataset.pbtxt).
void set_render_randomisation(FakeProcessContext& ctx) {
  ctx.set_param("floor_tint_brightness", std::vector<double>{0.5, 1.0});
  ctx.set_param("floor_tint_saturation", std::vector<double>{0.0, 0.5});
  ctx.set_param("floor_texrepeat_scale", std::vector<double>{0.5, 2.0});
  ctx.set_param("light_cone_rad", 40 * M_PI / 180);
  ctx.set_param("light_diffuse", std::vector<double>{0.3, 0.9});
  ctx.set_param("ambient_light", std::vector<double>{0.15, 0.5});
  ctx.set_param("exposure_gain", std::vector<double>{0.7, 1.3});
  ctx.set_param("image_noise_sigma", std::vector<double>{0.0, 6.0});
  ctx.set_param("image_blur_sigma_px", std::vector<double>{0.0, 1.2});
}

// Images of a world run for 0.4 s (7 frames at 15 Hz) with the robot standing still.
struct Frames {
  std::vector<cv::Mat> rgb, mask, depth;
};
Frames run_frames(FakeProcessContext& ctx, SimWorldNode& node) {
  Frames f;
  ctx.set_param("render_mask", true);
  ctx.set_param("render_depth", true);
  const Status s = node.open(ctx);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return f;
  const Status run = ctx.run_source(node, 4 * kSecond / 10);
  EXPECT_TRUE(run.ok()) << run.message();
  for (const auto& [stamp, frame] : ctx.outputs<ImageFrame>("image")) f.rgb.push_back(frame->pixels);
  for (const auto& [stamp, frame] : ctx.outputs<ImageFrame>("mask")) f.mask.push_back(frame->pixels);
  for (const auto& [stamp, frame] : ctx.outputs<ImageFrame>("depth")) f.depth.push_back(frame->pixels);
  return f;
}

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L1) / a.total(); }

TEST(SimWorldNode, RenderRandomisationChangesEachImageButNotTheGroundTruth) {
  SimWorldNode plain_node, varied_node;
  FakeProcessContext plain_ctx(plain_node), varied_ctx(varied_node);
  set_render_randomisation(varied_ctx);
  const Frames plain = run_frames(plain_ctx, plain_node), varied = run_frames(varied_ctx, varied_node);
  ASSERT_EQ(plain.rgb.size(), 7u);
  ASSERT_EQ(varied.rgb.size(), plain.rgb.size());
  ASSERT_EQ(varied.mask.size(), plain.mask.size());
  for (size_t k = 0; k < plain.rgb.size(); ++k) {
    EXPECT_GT(mean_abs_difference(plain.rgb[k], varied.rgb[k]), 3.0) << "frame " << k;
    // Same physics, same ground truth: randomisation touches the RGB only.
    EXPECT_EQ(cv::norm(plain.mask[k], varied.mask[k], cv::NORM_INF), 0.0) << "frame " << k;
    EXPECT_EQ(cv::norm(plain.depth[k], varied.depth[k], cv::NORM_INF), 0.0) << "frame " << k;
  }
  // The robot stands still: late frames show the same state, and the same mask, but a new look every time.
  const size_t a = plain.rgb.size() - 2, b = plain.rgb.size() - 1;
  EXPECT_EQ(cv::norm(plain.mask[a], plain.mask[b], cv::NORM_INF), 0.0);
  EXPECT_LT(mean_abs_difference(plain.rgb[a], plain.rgb[b]), 0.5);
  EXPECT_GT(mean_abs_difference(varied.rgb[a], varied.rgb[b]), 3.0);
}

TEST(SimWorldNode, RenderRandomisationIsSeededByTheGraph) {
  SimWorldNode first_node, second_node, other_seed_node;
  FakeProcessContext first(first_node), second(second_node), other_seed(other_seed_node);
  set_render_randomisation(first);
  set_render_randomisation(second);
  set_render_randomisation(other_seed);
  other_seed.set_seed(99);
  const Frames a = run_frames(first, first_node), b = run_frames(second, second_node),
               c = run_frames(other_seed, other_seed_node);
  ASSERT_EQ(a.rgb.size(), 7u);
  ASSERT_EQ(b.rgb.size(), a.rgb.size());
  ASSERT_EQ(c.rgb.size(), a.rgb.size());
  for (size_t k = 0; k < a.rgb.size(); ++k) EXPECT_EQ(cv::norm(a.rgb[k], b.rgb[k], cv::NORM_INF), 0.0) << k;
  // Another graph seed draws another trial too, so only the looks are compared: the floor far ahead (top rows).
  const cv::Rect far_floor(0, 0, a.rgb[0].cols, a.rgb[0].rows / 4);
  EXPECT_GT(mean_abs_difference(a.rgb[3](far_floor), c.rgb[3](far_floor)), 3.0);
}

TEST(SimWorldNode, NeutralRandomisationSettingsGiveTheDefaultImages) {
  SimWorldNode default_node, neutral_node;
  FakeProcessContext default_ctx(default_node), neutral_ctx(neutral_node);
  neutral_ctx.set_param("floor_tint_brightness", std::vector<double>{1.0, 1.0});
  neutral_ctx.set_param("floor_tint_saturation", std::vector<double>{0.0, 0.0});
  neutral_ctx.set_param("floor_texrepeat_scale", std::vector<double>{1.0, 1.0});
  neutral_ctx.set_param("light_cone_rad", 0.0);
  neutral_ctx.set_param("image_noise_sigma", std::vector<double>{0.0, 0.0});
  neutral_ctx.set_param("image_blur_sigma_px", std::vector<double>{0.0, 0.0});
  const Frames a = run_frames(default_ctx, default_node), b = run_frames(neutral_ctx, neutral_node);
  ASSERT_EQ(a.rgb.size(), 7u);
  ASSERT_EQ(b.rgb.size(), a.rgb.size());
  for (size_t k = 0; k < a.rgb.size(); ++k) EXPECT_EQ(cv::norm(a.rgb[k], b.rgb[k], cv::NORM_INF), 0.0) << k;
}

TEST(SimWorldNode, BadRandomisationRangesFailOpenNamingTheParameter) {
  const std::vector<std::pair<std::string, ParamValue>> bad = {
      {"floor_tint_brightness", std::vector<double>{0.9, 0.2}},  // min > max
      {"floor_tint_saturation", std::vector<double>{-0.2, 0.5}},  // negative
      {"floor_texrepeat_scale", std::vector<double>{0.0, 2.0}},
      {"light_cone_rad", 120 * M_PI / 180},
      {"light_diffuse", std::vector<double>{-0.1, 0.5}},
      {"image_blur_sigma_px", std::vector<double>{2.0, 1.0}},
      {"image_noise_sigma", std::vector<double>{-1.0}},
      {"image_noise_sigma", std::vector<double>{1.0, 2.0, 3.0}},
      {"exposure_gain", std::vector<double>{1.3, 0.7}},
  };
  for (const auto& [name, value] : bad) {
    SimWorldNode node;
    FakeProcessContext ctx(node);
    ctx.set_param(name, value);
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok()) << name;
    EXPECT_NE(s.message().find(name), std::string::npos) << s.message();
    RecordProperty(name, s.message());
  }
}

TEST(SimWorldNode, BadParametersAndAssetsFailOpenWithAClearMessage) {
  {
    // A goal and the ranges are two numbers each: a graph with another count never reaches the node (the runtime
    // names the parameter, tests/validator_test.cpp), and the test double refuses it too.
    SimWorldNode node;
    EXPECT_EQ(node.contract().find_param("goal")->type, ParamType::kVector2);
    EXPECT_EQ(node.contract().find_param("ground_friction")->type, ParamType::kRange);
    EXPECT_EQ(node.contract().find_param("ambient_light")->type, ParamType::kRange);
    FakeProcessContext ctx(node);
    EXPECT_THROW(ctx.set_param("goal", std::vector<double>{1.0}), std::invalid_argument);
    EXPECT_THROW(ctx.set_param("ambient_light", std::vector<double>{0.5}), std::invalid_argument);
  }
  {
    // min > max is the runtime's check too; the world's own validation still refuses it.
    SimWorldNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("ground_friction", std::vector<double>{0.6, 0.2});
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("ground friction"), std::string::npos) << s.message();
  }
  {
    SimWorldNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("assets_dir", std::string("/nonexistent/assets"));
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("/nonexistent/assets/box_texture.png"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace pushflow::sim_world
