// region_tracker, the node: with its shipped contour model (which must match the shipped mesh) it tracks the box in
// a frame the simulated world rendered, from the predictor's T_W_O and then from its own last pose; a seed off the
// box, behind the camera or a frame it cannot use give no pose and are counted; a model of another mesh or a
// missing file stops open() with the parameter's name.

#include "region_tracker_node.h"

#include <pushflow/assets.h>
#include <pushflow/pose_conversions.h>
#include <pushflow/testing/fake_process_context.h>

#include <sim/camera_renderer.h>
#include <sim/push_world.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>

namespace pushflow::region_tracker {
namespace {

using testing::FakeProcessContext;

constexpr int64_t kStamp = 1'000'000'000;

// The world at a push's start, its frame with K and T_W_C, and the box's true pose.
struct Frame {
  ImageFrame image;
  Eigen::Isometry3d T_W_O;
  Eigen::Isometry3d T_C_O;

  Frame() {
    std::unique_ptr<sim::PushWorld> world;
    EXPECT_TRUE(sim::PushWorld::create(sim::PushWorldConfig{}, &world).ok());
    world->reset(/*seed=*/7);
    std::unique_ptr<sim::CameraRenderer> renderer;
    EXPECT_TRUE(sim::CameraRenderer::create(*world, &renderer).ok());
    sim::RenderedFrame rendered;
    EXPECT_TRUE(renderer->render(*world, {true, false, false}, &rendered).ok());
    const camera::PinholeCamera k = world->intrinsics();
    image.pixels = rendered.rgb;
    image.camera = camera_info_to_msg(k.width, k.height, k.fx, k.fy, k.cx, k.cy, world->T_R_C(), kStamp);
    EXPECT_TRUE(stamp_camera_pose(world->T_W_R(), kStamp, &image.camera).ok());
    T_W_O = world->T_W_O();
    T_C_O = (world->T_W_R() * world->T_R_C()).inverse() * T_W_O;
  }
};

const Frame& frame() {
  static const Frame f;
  return f;
}

double distance_m(const msg::Pose& pose, const Eigen::Isometry3d& truth) {
  Eigen::Isometry3d T;
  EXPECT_TRUE(pose_from_msg(pose, "pose", &T).ok());
  return (T.translation() - truth.translation()).norm();
}

TEST(RegionTrackerNode, TracksFromThePredictionThenFromItsLastPose) {
  RegionTrackerNode node;
  FakeProcessContext ctx(node, "tracker");
  ASSERT_TRUE(node.open(ctx).ok()) << "the shipped contour model matches the shipped mesh";
  ctx.set_stamp_ns(kStamp);
  ctx.set_input("image", frame().image, kStamp);
  ctx.set_input("seed", pose_to_msg(frame().T_W_O, kStamp, frames::kWorld, frames::kObject), kStamp);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(ctx.fire(node).ok());
  const auto poses = ctx.outputs<msg::Pose>("object_pose");
  const auto camera_poses = ctx.outputs<msg::Pose>("object_pose_camera");
  ASSERT_EQ(poses.size(), 3u);
  ASSERT_EQ(camera_poses.size(), 3u);
  for (const auto& [stamp, pose] : poses) {
    EXPECT_EQ(stamp, kStamp);
    EXPECT_EQ(pose->header().frame_id(), frames::kWorld);
    EXPECT_LT(distance_m(*pose, frame().T_W_O), 0.005);
  }
  EXPECT_LT(distance_m(*camera_poses.back().second, frame().T_C_O), 0.005);
  EXPECT_GT(ctx.last_output<msg::Scalar>("confidence")->value(), 0.7);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("seeded_by_prediction"), 1);
  EXPECT_EQ(ctx.metrics().at("seeded_by_last_pose"), 2);
  EXPECT_EQ(ctx.metrics().at("poses"), 3);
}

TEST(RegionTrackerNode, AReseedWinsAndANewSequenceStartsAfresh) {
  RegionTrackerNode node;
  FakeProcessContext ctx(node, "tracker");
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_stamp_ns(kStamp);
  ctx.set_input("image", frame().image, kStamp);
  msg::Scalar scene;
  scene.set_value(1);
  ctx.set_input("sequence", scene, kStamp);
  Eigen::Isometry3d off = frame().T_W_O;
  off.translation().y() += 0.3;  // a prediction off the box: the reseed must win over it
  ctx.set_input("seed", pose_to_msg(off, kStamp, frames::kWorld, frames::kObject), kStamp);
  ctx.set_input("reseed", pose_to_msg(frame().T_C_O, kStamp, frames::kCamera, frames::kObject), kStamp);
  ASSERT_TRUE(ctx.fire(node).ok());
  ASSERT_NE(ctx.last_output<msg::Pose>("object_pose_camera"), nullptr);
  EXPECT_LT(distance_m(*ctx.last_output<msg::Pose>("object_pose_camera"), frame().T_C_O), 0.005);
  ASSERT_TRUE(ctx.fire(node).ok());  // the same scene: seeded by the last pose
  scene.set_value(2);
  ctx.set_input("sequence", scene, kStamp);
  ASSERT_TRUE(ctx.fire(node).ok());  // a new scene: nothing to start from
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("seeded_by_reseed"), 1);
  EXPECT_EQ(ctx.metrics().at("seeded_by_prediction"), 0);
  EXPECT_EQ(ctx.metrics().at("seeded_by_last_pose"), 1);
  EXPECT_EQ(ctx.metrics().at("sequences"), 2);
  EXPECT_EQ(ctx.metrics().at("frames_without_seed"), 1);
}

// A frame whose seed is off the box gives no pose, and the frame after it starts from the last confident pose, not
// from wherever that frame's tracking ended.
TEST(RegionTrackerNode, AfterALowConfidenceFrameTheLastConfidentPoseSeeds) {
  RegionTrackerNode node;
  FakeProcessContext ctx(node, "tracker");
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_stamp_ns(kStamp);
  ctx.set_input("image", frame().image, kStamp);
  ctx.set_input("seed", pose_to_msg(frame().T_C_O, kStamp, frames::kCamera, frames::kObject), kStamp);
  ASSERT_TRUE(ctx.fire(node).ok());
  Eigen::Isometry3d aside = frame().T_C_O;
  aside.translation().x() += 0.4;  // on the bare floor, out of the lines' reach
  ctx.set_input("seed", pose_to_msg(aside, kStamp + 1, frames::kCamera, frames::kObject), kStamp + 1);
  ASSERT_TRUE(ctx.fire(node).ok());
  ASSERT_TRUE(ctx.fire(node).ok());  // no new seed
  const auto poses = ctx.outputs<msg::Pose>("object_pose_camera");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_LT(distance_m(*poses.back().second, frame().T_C_O), 0.005);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("low_confidence"), 1);
  EXPECT_EQ(ctx.metrics().at("seeded_by_last_pose"), 1);
}

TEST(RegionTrackerNode, GivesNoPoseWithoutASeedOrForABadOne) {
  RegionTrackerNode node;
  FakeProcessContext ctx(node, "tracker");
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_stamp_ns(kStamp);
  ctx.set_input("image", frame().image, kStamp);
  ASSERT_TRUE(ctx.fire(node).ok());  // no seed yet
  Eigen::Isometry3d behind = frame().T_C_O;
  behind.translation().z() = -0.5;
  ctx.set_input("seed", pose_to_msg(behind, kStamp, frames::kCamera, frames::kObject), kStamp);
  ASSERT_TRUE(ctx.fire(node).ok());
  // Learn the box at its true pose, then a seed 0.4 m to the side, on the bare floor.
  ctx.set_input("seed", pose_to_msg(frame().T_C_O, kStamp, frames::kCamera, frames::kObject), kStamp);
  ASSERT_TRUE(ctx.fire(node).ok());
  Eigen::Isometry3d aside = frame().T_C_O;
  aside.translation().x() += 0.4;
  ctx.set_input("seed", pose_to_msg(aside, kStamp + 1, frames::kCamera, frames::kObject), kStamp + 1);
  ASSERT_TRUE(ctx.fire(node).ok());
  EXPECT_EQ(ctx.outputs<msg::Pose>("object_pose_camera").size(), 1u);
  // A frame without intrinsics is an error.
  ImageFrame no_camera = frame().image;
  no_camera.camera.set_fx(0);
  ctx.set_input("image", no_camera, kStamp);
  EXPECT_FALSE(node.process(ctx).ok());
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("frames_without_seed"), 1);
  EXPECT_EQ(ctx.metrics().at("no_pose"), 1);
  EXPECT_EQ(ctx.metrics().at("low_confidence"), 1);
  EXPECT_EQ(ctx.metrics().at("poses"), 1);
}

TEST(RegionTrackerNode, RefusesAMissingModelOrOneOfAnotherMesh) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("region_tracker_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  {
    RegionTrackerNode node;
    FakeProcessContext ctx(node, "tracker");
    ctx.set_param("model", dir + "/missing.pfcontour");
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("parameter 'model'"), std::string::npos) << s.message();
  }
  {
    // The shipped mesh with one more comment line: other bytes, so another SHA-256.
    std::ifstream in(asset_path("obj_000001.ply"), std::ios::binary);
    std::string ply((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ply.insert(ply.find('\n') + 1, "comment another mesh\n");
    std::ofstream(dir + "/other.ply", std::ios::binary) << ply;
    RegionTrackerNode node;
    FakeProcessContext ctx(node, "tracker");
    ctx.set_param("mesh", dir + "/other.ply");
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("rebuild it with pushflow-contour-model"), std::string::npos) << s.message();
  }
  {
    RegionTrackerNode node;
    FakeProcessContext ctx(node, "tracker");
    ctx.set_param("scales", std::vector<double>{5, 2.5});
    EXPECT_NE(node.open(ctx).message().find("parameter 'scales'"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pushflow::region_tracker
