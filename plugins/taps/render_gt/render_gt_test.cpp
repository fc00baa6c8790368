// render_gt: the depth and mask it renders for a frame of the simulated world, from the frame's camera and the
// world's poses, equal the world's own (the robot anywhere in the room, the box tipped); an occluder image hides the
// box; stale poses and bad parameters are answered, not rendered.

#include "render_gt_node.h"

#include <pushflow/pose_conversions.h>
#include <pushflow/testing/fake_process_context.h>

#include <sim/camera_renderer.h>
#include <sim/push_world.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

namespace pushflow::render_gt {
namespace {

using testing::FakeProcessContext;

constexpr int64_t kStamp = 2'000'000'000;

// A simulated world with its camera mount off the drawing, the robot away from the origin and the box ahead of it.
struct Scene {
  std::unique_ptr<sim::PushWorld> world;
  sim::RenderedFrame frame;  // the world's own depth and mask
  ImageFrame image;          // an image of the frame's size, with its camera

  explicit Scene(const Eigen::Isometry3d& T_R_O, double pitch_down_deg = 30) {
    sim::PushWorldConfig config;
    config.camera.pitch_down_rad = pitch_down_deg * M_PI / 180;
    config.camera.mount_error.translation() = Eigen::Vector3d(0.01, -0.02, 0.005);
    config.camera.mount_error.linear() = Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
    EXPECT_TRUE(sim::PushWorld::create(config, &world).ok());
    sim::RobotPlanarState robot;
    robot.x = 1.5;
    robot.y = -2.0;
    robot.theta = 0.7;
    world->teleport(robot, Eigen::Isometry3d::Identity());
    world->teleport(robot, world->T_W_R() * T_R_O);
    std::unique_ptr<sim::CameraRenderer> renderer;
    EXPECT_TRUE(sim::CameraRenderer::create(*world, &renderer).ok());
    sim::RenderRequest request;
    request.rgb = false;
    request.depth = request.mask = true;
    EXPECT_TRUE(renderer->render(*world, request, &frame).ok());
    const camera::PinholeCamera k = world->intrinsics();
    image.pixels = cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar(0, 0, 0));
    image.camera = camera_info_to_msg(k.width, k.height, k.fx, k.fy, k.cx, k.cy, world->T_R_C(), kStamp);
  }

  // Feeds the frame and the world's poses (stamped age_s before it) to the node.
  void feed(FakeProcessContext& ctx, double age_s = 0) const {
    const int64_t pose_ns = kStamp - static_cast<int64_t>(age_s * 1e9);
    ctx.set_stamp_ns(kStamp);
    ctx.set_input("image", image, kStamp);
    ctx.set_input("robot_pose", pose_to_msg(world->T_W_R(), pose_ns, "W", "R"), pose_ns);
    ctx.set_input("object_pose", pose_to_msg(world->T_W_O(), pose_ns, "W", "O"), pose_ns);
  }
};

double iou(const cv::Mat& a, const cv::Mat& b) {
  const int both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return either ? static_cast<double>(both) / either : 1.0;
}

Eigen::Isometry3d box_ahead(double tilt_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.95, 0.12, 0.19);
  T.linear() =
      (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return T;
}

TEST(RenderGt, RendersTheWorldsOwnDepthAndMaskFromTheFramesCameraAndPoses) {
  for (const double tilt : {0.0, 0.15}) {
    const Scene scene(box_ahead(tilt));
    ASSERT_GT(cv::countNonZero(scene.frame.mask), 2000) << "the box should be well in view";
    RenderGtNode node;
    FakeProcessContext ctx(node);
    ASSERT_TRUE(node.open(ctx).ok());
    scene.feed(ctx);
    ASSERT_TRUE(node.process(ctx).ok()) << ctx.log_text();
    const auto depth = ctx.outputs<ImageFrame>("depth");
    const auto mask = ctx.outputs<ImageFrame>("mask");
    ASSERT_EQ(depth.size(), 1u);
    ASSERT_EQ(mask.size(), 1u);
    EXPECT_EQ(depth[0].first, kStamp);
    EXPECT_EQ(mask[0].second->camera.SerializeAsString(), scene.image.camera.SerializeAsString());
    EXPECT_GT(iou(mask[0].second->pixels, scene.frame.mask), 0.995) << "tilt " << tilt;
    cv::Mat difference;
    cv::absdiff(depth[0].second->pixels, scene.frame.depth, difference);
    EXPECT_GT(cv::countNonZero(difference < 0.002), 0.995 * difference.total()) << "tilt " << tilt;
    ASSERT_TRUE(node.close(ctx).ok());
    EXPECT_EQ(ctx.metrics().at("frames_rendered"), 1);
  }
}

TEST(RenderGt, TheBumperHidesTheBoxBehindIt) {
  // The box on the bumper, the camera looking down steeply enough to see the bumper's top cut the box's near face.
  Eigen::Isometry3d T_R_O = Eigen::Isometry3d::Identity();
  T_R_O.translation() = Eigen::Vector3d(0.495 + 0.165, 0, 0.1825);
  const Scene scene(T_R_O, /*pitch_down_deg=*/60);
  RenderGtNode full, short_body;
  FakeProcessContext full_ctx(full), short_ctx(short_body);
  short_ctx.set_param("robot_length_m", 0.3);  // the bumper behind the camera
  for (auto [node, ctx] : {std::pair{&full, &full_ctx}, std::pair{&short_body, &short_ctx}}) {
    ASSERT_TRUE(node->open(*ctx).ok());
    scene.feed(*ctx);
    const Status s = node->process(*ctx);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  const cv::Mat& with_bumper = full_ctx.outputs<ImageFrame>("mask")[0].second->pixels;
  const cv::Mat& without_bumper = short_ctx.outputs<ImageFrame>("mask")[0].second->pixels;
  EXPECT_GT(iou(with_bumper, scene.frame.mask), 0.995);
  EXPECT_GT(cv::countNonZero(without_bumper), cv::countNonZero(with_bumper) + 100)
      << "a bumper behind the camera should hide nothing of the box";
}

TEST(RenderGt, AnOccluderImageHidesTheBoxWhereItIsSet) {
  const Scene scene(box_ahead(0));
  const std::string path = ::testing::TempDir() + "/render_gt_occluder_" + std::to_string(getpid()) + ".png";
  cv::Mat occluder(scene.image.pixels.size(), CV_8UC1, cv::Scalar(0));
  occluder.colRange(0, occluder.cols / 2).setTo(255);  // the left half of the image
  ASSERT_TRUE(cv::imwrite(path, occluder));
  RenderGtNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("occluder_mask", path);
  ASSERT_TRUE(node.open(ctx).ok());
  scene.feed(ctx);
  ASSERT_TRUE(node.process(ctx).ok()) << ctx.log_text();
  const cv::Mat& mask = ctx.outputs<ImageFrame>("mask")[0].second->pixels;
  EXPECT_EQ(cv::countNonZero(mask.colRange(0, mask.cols / 2)), 0);
  EXPECT_EQ(cv::countNonZero(mask.colRange(mask.cols / 2, mask.cols)),
            cv::countNonZero(scene.frame.mask.colRange(mask.cols / 2, mask.cols)));
  std::filesystem::remove(path);
}

TEST(RenderGt, FramesWithStalePosesAreCountedNotRendered) {
  const Scene scene(box_ahead(0));
  RenderGtNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  scene.feed(ctx, /*age_s=*/0.25);
  ASSERT_TRUE(node.process(ctx).ok());
  EXPECT_TRUE(ctx.outputs<ImageFrame>("mask").empty());
  EXPECT_NE(ctx.log_text().find("no motion-capture pose within 0.1 s before it"), std::string::npos) << ctx.log_text();
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("frames_without_pose"), 1);
}

TEST(RenderGt, BadParametersAndFramesAreErrorsThatNameThem) {
  {
    RenderGtNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("occluder_mask", std::string("/nonexistent/occluder.png"));
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("parameter 'occluder_mask': cannot read '/nonexistent/occluder.png'"), std::string::npos)
        << s.message();
  }
  {
    const Scene scene(box_ahead(0));
    const std::string path = ::testing::TempDir() + "/render_gt_small_" + std::to_string(getpid()) + ".png";
    ASSERT_TRUE(cv::imwrite(path, cv::Mat(10, 20, CV_8UC1, cv::Scalar(255))));
    RenderGtNode node;
    FakeProcessContext ctx(node);
    ctx.set_param("occluder_mask", path);
    ASSERT_TRUE(node.open(ctx).ok());
    scene.feed(ctx);
    const Status s = node.process(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("is 20x10, the frames are 640x360"), std::string::npos) << s.message();
    std::filesystem::remove(path);
  }
  {
    Scene scene(box_ahead(0));
    scene.image.camera.set_fx(-5);
    RenderGtNode node;
    FakeProcessContext ctx(node);
    ASSERT_TRUE(node.open(ctx).ok());
    scene.feed(ctx);
    const Status s = node.process(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("the scene for the frames"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace pushflow::render_gt
