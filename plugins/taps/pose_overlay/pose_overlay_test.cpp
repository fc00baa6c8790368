#include "overlay_drawing.h"
#include "pose_overlay_node.h"

#include "object_model/triangle_mesh.h"

#include <pushflow/assets.h>
#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

namespace pushflow::pose_overlay {
namespace {

namespace fs = std::filesystem;
using camera::PinholeCamera;
using roi::RoiGeometry;
using testing::FakeProcessContext;

// ---------------------------------------------------------------------------------------------------------------
// The geometry helpers.

TEST(ClipSegment, CutsASegmentToTheRectangle) {
  Eigen::Vector2d a(-10, 5), b(20, 5);
  ASSERT_TRUE(clip_segment(&a, &b, 0, 0, 10, 10));
  EXPECT_NEAR(a.x(), 0, 1e-12);
  EXPECT_NEAR(b.x(), 10, 1e-12);
  EXPECT_NEAR(a.y(), 5, 1e-12);
  Eigen::Vector2d c(-10, -10), d(30, 30);  // the diagonal
  ASSERT_TRUE(clip_segment(&c, &d, 0, 0, 10, 10));
  EXPECT_TRUE(c.isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(d.isApprox(Eigen::Vector2d(10, 10)));
}

TEST(ClipSegment, RejectsASegmentOutsideAndKeepsOneInside) {
  Eigen::Vector2d a(-10, 20), b(20, 20);
  EXPECT_FALSE(clip_segment(&a, &b, 0, 0, 10, 10));
  EXPECT_DOUBLE_EQ(a.x(), -10);  // unchanged
  Eigen::Vector2d c(2, 3), d(4, 5);
  ASSERT_TRUE(clip_segment(&c, &d, 0, 0, 10, 10));
  EXPECT_EQ(c, Eigen::Vector2d(2, 3));
  EXPECT_EQ(d, Eigen::Vector2d(4, 5));
}

TEST(DrawSegment3d, CutsThePartBehindTheCameraAndSkipsWhatIsWhollyBehind) {
  const PinholeCamera camera{100, 100, 50, 50, 101, 101};
  cv::Mat bgr(101, 101, CV_8UC3, cv::Scalar::all(0));
  EXPECT_FALSE(draw_segment_3d(bgr, {0, 0, -1}, {0.1, 0, -2}, camera, kEstimateColour, 1));
  EXPECT_EQ(cv::countNonZero(bgr.reshape(1)), 0);
  // From behind the camera to (0.2, 0, 1) m: drawn from the near-plane crossing (u = 450, clipped to the image)
  // to u = 70, along row 50.
  EXPECT_TRUE(draw_segment_3d(bgr, {0.2, 0, -1}, {0.2, 0, 1}, camera, kEstimateColour, 1));
  EXPECT_GT(bgr.at<cv::Vec3b>(50, 90)[1], 200);
  EXPECT_EQ(bgr.at<cv::Vec3b>(50, 60), cv::Vec3b(0, 0, 0));
}

// ---------------------------------------------------------------------------------------------------------------
// The node, on a synthetic 640 x 360 frame.

constexpr int64_t kStamp = 2'000'000'000;
const PinholeCamera kCamera{300.0, 300.0, 320.0, 180.0, 640, 360};

msg::CameraInfo camera_info(const Eigen::Isometry3d& T_R_C) {
  msg::CameraInfo info;
  info.set_fx(kCamera.fx);
  info.set_fy(kCamera.fy);
  info.set_cx(kCamera.cx);
  info.set_cy(kCamera.cy);
  info.set_width(kCamera.width);
  info.set_height(kCamera.height);
  *info.mutable_t_r_c() = pose_to_msg(T_R_C, 0, "R", "C");
  return info;
}

// A grey frame with its camera: T_R_C, and T_W_C = T_W_R T_R_C stamped at capture.
ImageFrame grey_frame(const Eigen::Isometry3d& T_R_C = Eigen::Isometry3d::Identity(),
                      const Eigen::Isometry3d& T_W_R = Eigen::Isometry3d::Identity()) {
  ImageFrame frame{cv::Mat(kCamera.height, kCamera.width, CV_8UC3, cv::Scalar(70, 70, 70)), camera_info(T_R_C)};
  EXPECT_TRUE(stamp_camera_pose(T_W_R, kStamp, &frame.camera).ok());
  return frame;
}

// The box 2.5 m in front of the camera, turned so that its 8 corners project to 8 distinct points near the centre.
Eigen::Isometry3d box_in_camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.0, 0.0, 2.5);
  return T;
}

// RoI border pixels: columns 250 and 389, rows 110 and 249 (the square's outer edge lies on pixel edges).
RoiFrame roi_message() {
  RoiFrame roi;
  RoiGeometry::from_square(249.5, 109.5, 140.0, 256).to_msg(&roi.geometry);
  roi.crop.camera = camera_info(Eigen::Isometry3d::Identity());
  return roi;
}

std::array<Eigen::Vector2d, 8> projected_corners(const Eigen::Isometry3d& T_C_O) {
  object_model::TriangleMesh mesh;
  EXPECT_TRUE(object_model::read_ply_mesh(pushflow::asset_path("obj_000001.ply"), 0.001, &mesh)
                  .ok());
  std::array<Eigen::Vector2d, 8> uv;
  const auto corners = mesh.bounding_box_corners_m();
  for (int k = 0; k < 8; ++k) uv[k] = kCamera.project(T_C_O * corners[k]);
  return uv;
}

cv::Vec3b pixel_at(const cv::Mat& bgr, const Eigen::Vector2d& uv) {
  return bgr.at<cv::Vec3b>(static_cast<int>(std::lround(uv.y())), static_cast<int>(std::lround(uv.x())));
}

bool is_green(const cv::Vec3b& p) { return p[1] > 180 && p[0] < 100 && p[2] < 100; }
bool is_red(const cv::Vec3b& p) { return p[2] > 150 && p[0] < 100 && p[1] < 100; }
bool is_yellow(const cv::Vec3b& p) { return p[1] > 200 && p[2] > 200 && p[0] < 60; }

class PoseOverlayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pose_overlay_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    ctx_.set_param("out_dir", dir_.string());
    ctx_.set_param("save_every_n", int64_t{1});
    ctx_.set_stamp_ns(kStamp);
  }
  void TearDown() override { fs::remove_all(dir_); }

  cv::Mat read_overlay(int index) const {
    char name[32];
    std::snprintf(name, sizeof(name), "overlay_%04d.png", index);
    return cv::imread((dir_ / name).string(), cv::IMREAD_COLOR);
  }

  PoseOverlayNode node_;
  FakeProcessContext ctx_{node_, "overlay"};
  fs::path dir_;
};

TEST_F(PoseOverlayTest, DrawsTheEstimatedBoxGreenAndTheRoiYellow) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  ctx_.set_input("image", grey_frame(), kStamp);
  ctx_.set_input("estimate_camera", pose_to_msg(box_in_camera(), kStamp, "C", "O"), kStamp);
  ctx_.set_input("roi", roi_message(), kStamp);
  const Status status = node_.process(ctx_);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_TRUE(fs::exists(dir_ / "overlay_0000.png"));
  const cv::Mat bgr = read_overlay(0);
  ASSERT_EQ(bgr.size(), cv::Size(640, 360));

  for (const Eigen::Vector2d& uv : projected_corners(box_in_camera())) {
    ASSERT_GT(uv.x(), 250);  // inside the RoI, away from the legend, the inset and the caption
    ASSERT_LT(uv.x(), 389);
    EXPECT_TRUE(is_green(pixel_at(bgr, uv))) << "corner " << uv.transpose() << ": " << pixel_at(bgr, uv);
  }
  for (const cv::Point& p : {cv::Point(250, 180), cv::Point(389, 180), cv::Point(320, 110), cv::Point(320, 249)}) {
    EXPECT_TRUE(is_yellow(bgr.at<cv::Vec3b>(p))) << "RoI edge at " << p << ": " << bgr.at<cv::Vec3b>(p);
  }
  // Inside and outside the square, away from the drawing, the frame is as it came.
  EXPECT_EQ(bgr.at<cv::Vec3b>(120, 260), cv::Vec3b(70, 70, 70));
  EXPECT_EQ(bgr.at<cv::Vec3b>(300, 200), cv::Vec3b(70, 70, 70));
  // The inset of the RoI crop sits at the top-right corner, framed yellow.
  EXPECT_TRUE(is_yellow(bgr.at<cv::Vec3b>(100, 640 - 8 - 160 - 1)));
}

TEST_F(PoseOverlayTest, DrawsTheTruthThroughTheFramesCameraPose) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  Eigen::Isometry3d T_W_R = Eigen::Isometry3d::Identity(), T_R_C = Eigen::Isometry3d::Identity();
  T_W_R.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_R.translation() = Eigen::Vector3d(1.0, -2.0, 0.0);
  T_R_C.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_R_C.translation() = Eigen::Vector3d(0.3, 0.0, 0.8);
  const Eigen::Isometry3d T_W_O = T_W_R * T_R_C * box_in_camera();
  ctx_.set_input("image", grey_frame(T_R_C, T_W_R), kStamp);  // T_W_C from the frame's own camera
  ctx_.set_input("truth", pose_to_msg(T_W_O, kStamp, "W", "O"), kStamp);
  const Status status = node_.process(ctx_);
  ASSERT_TRUE(status.ok()) << status.message();
  const cv::Mat bgr = read_overlay(0);
  ASSERT_FALSE(bgr.empty());
  for (const Eigen::Vector2d& uv : projected_corners(box_in_camera())) {
    EXPECT_TRUE(is_red(pixel_at(bgr, uv))) << "corner " << uv.transpose() << ": " << pixel_at(bgr, uv);
  }
}

TEST_F(PoseOverlayTest, AnotherFramesEstimateIsNotDrawn) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  ctx_.set_input("image", grey_frame(), kStamp);
  ctx_.set_input("estimate_camera", pose_to_msg(box_in_camera(), kStamp - 66'000'000, "C", "O"), kStamp - 66'000'000);
  ASSERT_TRUE(node_.process(ctx_).ok());
  const cv::Mat bgr = read_overlay(0);
  ASSERT_FALSE(bgr.empty());
  for (const Eigen::Vector2d& uv : projected_corners(box_in_camera())) {
    EXPECT_EQ(pixel_at(bgr, uv), cv::Vec3b(70, 70, 70)) << "corner " << uv.transpose();
  }
}

TEST_F(PoseOverlayTest, SavesEveryNthFrameUpToMaxFrames) {
  ctx_.set_param("save_every_n", int64_t{2});
  ctx_.set_param("max_frames", int64_t{2});
  ASSERT_TRUE(node_.open(ctx_).ok());
  for (int i = 0; i < 7; ++i) {
    ctx_.set_stamp_ns(kStamp + i * 66'000'000);
    ctx_.set_input("image", grey_frame(), ctx_.stamp_ns());
    ASSERT_TRUE(node_.process(ctx_).ok());
  }
  EXPECT_TRUE(fs::exists(dir_ / "overlay_0000.png"));
  EXPECT_TRUE(fs::exists(dir_ / "overlay_0001.png"));
  EXPECT_FALSE(fs::exists(dir_ / "overlay_0002.png"));
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_NE(ctx_.log_text().find("wrote 2 overlays"), std::string::npos) << ctx_.log_text();
}

TEST_F(PoseOverlayTest, AnOutDirThatCannotBeCreatedIsAClearError) {
  fs::create_directories(dir_);
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "not a folder";
  ctx_.set_param("out_dir", (file / "overlays").string());
  const Status status = node_.open(ctx_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("out_dir"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find((file / "overlays").string()), std::string::npos) << status.message();
}

TEST_F(PoseOverlayTest, AWriteErrorNamesTheFile) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  fs::remove_all(dir_);  // the folder goes away during the run
  ctx_.set_input("image", grey_frame(), kStamp);
  const Status status = node_.process(ctx_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find((dir_ / "overlay_0000.png").string()), std::string::npos) << status.message();
}

TEST_F(PoseOverlayTest, AMissingModelIsAnOpenErrorNamingIt) {
  ctx_.set_param("model", std::string("no/such/model.ply"));
  const Status status = node_.open(ctx_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no/such/model.ply"), std::string::npos) << status.message();
}

TEST_F(PoseOverlayTest, SaveEveryNZeroWritesNothing) {
  ctx_.set_param("save_every_n", int64_t{0});
  ASSERT_TRUE(node_.open(ctx_).ok());
  ctx_.set_input("image", grey_frame(), kStamp);
  ASSERT_TRUE(node_.process(ctx_).ok());
  EXPECT_FALSE(fs::exists(dir_));
}

}  // namespace
}  // namespace pushflow::pose_overlay
