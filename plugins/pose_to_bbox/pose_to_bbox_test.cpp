#include "pose_to_bbox_node.h"
#include "roi_crop.h"
#include "roi_projection.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <fstream>

#include <unistd.h>

namespace pushflow::pose_to_bbox {
namespace {

using surface_codes::PinholeCamera;
using surface_codes::RoiGeometry;
using testing::FakeProcessContext;

// ---------------------------------------------------------------------------------------------------------------
// The maths.

std::array<Eigen::Vector3d, 8> box_corners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; ++k) c[k] = {k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()};
  return c;
}

const PinholeCamera kCamera{200.0, 200.0, 320.0, 180.0, 640, 360};

TEST(ProjectBox, MatchesHandComputedProjection) {
  // x = +-0.2 m at depths 2 and 4 m: u = 200 * 0.2 / 2 + 320 = 340 (nearest) down to 300; y = +-0.1 m: v in 170..190.
  const ProjectedBox p = project_box(box_corners({-0.2, -0.1, 2.0}, {0.2, 0.1, 4.0}), kCamera, 0.05);
  EXPECT_EQ(p.visibility, Visibility::kInFront);
  EXPECT_DOUBLE_EQ(p.box.u_min, 300.0);
  EXPECT_DOUBLE_EQ(p.box.u_max, 340.0);
  EXPECT_DOUBLE_EQ(p.box.v_min, 170.0);
  EXPECT_DOUBLE_EQ(p.box.v_max, 190.0);
}

TEST(ProjectBox, OffCentreBoxUsesTheExtremeCorners) {
  // x in 0.5..1.0 m at depths 2..3 m: u_min from x = 0.5 at z = 3 (353.33), u_max from x = 1.0 at z = 2 (420).
  const ProjectedBox p = project_box(box_corners({0.5, 0.2, 2.0}, {1.0, 0.4, 3.0}), kCamera, 0.05);
  EXPECT_NEAR(p.box.u_min, 200.0 * 0.5 / 3.0 + 320.0, 1e-12);
  EXPECT_NEAR(p.box.u_max, 420.0, 1e-12);
  EXPECT_NEAR(p.box.v_min, 200.0 * 0.2 / 3.0 + 180.0, 1e-12);
  EXPECT_NEAR(p.box.v_max, 220.0, 1e-12);
}

TEST(ProjectBox, CutsAtTheNearPlaneWhenPartlyBehind) {
  // z from -1 to 1 with the near plane at 0.5: the part in front spans x = +-0.2 at z = 0.5 (u = 240..400).
  const ProjectedBox p = project_box(box_corners({-0.2, -0.1, -1.0}, {0.2, 0.1, 1.0}), kCamera, 0.5);
  EXPECT_EQ(p.visibility, Visibility::kClippedAtNearPlane);
  EXPECT_NEAR(p.box.u_min, 240.0, 1e-9);
  EXPECT_NEAR(p.box.u_max, 400.0, 1e-9);
  EXPECT_NEAR(p.box.v_min, 140.0, 1e-9);
  EXPECT_NEAR(p.box.v_max, 220.0, 1e-9);
}

TEST(ProjectBox, WhollyBehindTheCameraHasNoBox) {
  EXPECT_EQ(project_box(box_corners({-0.2, -0.1, -3.0}, {0.2, 0.1, -1.0}), kCamera, 0.05).visibility,
            Visibility::kBehindCamera);
  // In front of the camera but nearer than the near plane counts as behind it.
  EXPECT_EQ(project_box(box_corners({-0.2, -0.1, 0.01}, {0.2, 0.1, 0.04}), kCamera, 0.05).visibility,
            Visibility::kBehindCamera);
}

TEST(SquareAndPad, SquaresOnTheLargerSideAroundTheCentreThenPads) {
  const RoiGeometry g = square_and_pad({300.0, 170.0, 340.0, 190.0}, 1.5, 256);  // 40 x 20 box at (320, 180)
  EXPECT_DOUBLE_EQ(g.side_px(), 60.0);
  EXPECT_DOUBLE_EQ(g.left_edge(), 290.0);
  EXPECT_DOUBLE_EQ(g.top_edge(), 150.0);
  EXPECT_DOUBLE_EQ(g.scale, 60.0 / 256.0);
  EXPECT_DOUBLE_EQ(g.x0, 290.0 + 0.5 * 60.0 / 256.0);
  const RoiGeometry tall = square_and_pad({10.0, 0.0, 20.0, 100.0}, 1.0, 100);
  EXPECT_DOUBLE_EQ(tall.side_px(), 100.0);
  EXPECT_DOUBLE_EQ(tall.left_edge(), -35.0);  // a square may reach past the image; the crop pads it
  EXPECT_DOUBLE_EQ(square_and_pad({5.0, 5.0, 5.0, 5.0}, 1.5, 64).side_px(), 1.0);  // never empty
}

TEST(OverlapsImage, CountsAnyOverlapWithThePixels) {
  EXPECT_TRUE(overlaps_image({-100.0, -100.0, 0.0, 0.0}, 640, 360));
  EXPECT_TRUE(overlaps_image({639.0, 359.0, 800.0, 800.0}, 640, 360));
  EXPECT_FALSE(overlaps_image({-100.0, 10.0, -0.6, 20.0}, 640, 360));
  EXPECT_FALSE(overlaps_image({10.0, 359.6, 20.0, 400.0}, 640, 360));
}

// The image bilinearly at (x, y) in pixel-centre coordinates, exactly, with pixels outside it at `pad`.
double reference_sample(const cv::Mat& image, double x, double y, int channel, double pad) {
  const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
  const double fx = x - c, fy = y - r;
  const auto at = [&](int col, int row) {
    if (col < 0 || row < 0 || col >= image.cols || row >= image.rows) return pad;
    return static_cast<double>(image.ptr<uint8_t>(row)[col * image.channels() + channel]);
  };
  return (1 - fy) * ((1 - fx) * at(c, r) + fx * at(c + 1, r)) + fy * ((1 - fx) * at(c, r + 1) + fx * at(c + 1, r + 1));
}

// How far the RoI image exceeds what sampling the image at to_image of each RoI pixel centre allows: a value
// rounded to 8 bits (0.5, plus 1/64 for intermediate rounding) at a position off by up to quantum_px / 2 per axis,
// which moves the value by at most the local slope (the largest step between neighbouring pixels, the pad included)
// times that. <= 0 when every pixel is within its bound.
double worst_excess(const cv::Mat& image, const RoiGeometry& g, const cv::Mat& roi, double pad, double quantum_px) {
  const auto at = [&](int col, int row, int k) {
    if (col < 0 || row < 0 || col >= image.cols || row >= image.rows) return pad;
    return static_cast<double>(image.ptr<uint8_t>(row)[col * image.channels() + k]);
  };
  double worst = -1e9;
  for (int i = 0; i < g.size; ++i) {
    for (int j = 0; j < g.size; ++j) {
      const Eigen::Vector2d p = g.to_image({j, i});
      const int c = static_cast<int>(std::floor(p.x())), r = static_cast<int>(std::floor(p.y()));
      for (int k = 0; k < image.channels(); ++k) {
        double slope_x = 0, slope_y = 0;
        for (int a = -1; a <= 2; ++a) {
          for (int b = -1; b <= 2; ++b) {
            slope_x = std::max(slope_x, std::abs(at(c + a + 1, r + b, k) - at(c + a, r + b, k)));
            slope_y = std::max(slope_y, std::abs(at(c + a, r + b + 1, k) - at(c + a, r + b, k)));
          }
        }
        const double error = std::abs(roi.ptr<uint8_t>(i)[j * image.channels() + k] -
                                      reference_sample(image, p.x(), p.y(), k, pad));
        worst = std::max(worst, error - (0.5 + 1.0 / 64 + (slope_x + slope_y) * quantum_px / 2));
      }
    }
  }
  return worst;
}

// A 3-channel ramp: channel 0 = x, channel 1 = y, channel 2 = (x + 2 y) / 3, all under 255.
cv::Mat ramp_rgb(int width, int height) {
  cv::Mat ramp(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) ramp.at<cv::Vec3b>(y, x) = cv::Vec3b(x, y, (x + 2 * y) / 3);
  return ramp;
}

TEST(CropRoi, WarpSamplesTheImageBilinearlyAtRoiPixelCentres) {
  // Bilinear interpolation reproduces a linear ramp exactly: value(x, y) = x + 2 y. (A float image: the warp path.)
  cv::Mat ramp(100, 120, CV_32FC1);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = static_cast<float>(x + 2 * y);
  const RoiGeometry g = RoiGeometry::from_square(20.3, 30.1, 50.0, 16);
  for (const cv::Mat& roi : {crop_roi(ramp, g, -1.0), crop_roi_warp(ramp, g, -1.0)}) {
    ASSERT_EQ(roi.size(), cv::Size(16, 16));
    for (int i = 0; i < 16; ++i) {
      for (int j = 0; j < 16; ++j) {
        const Eigen::Vector2d p = g.to_image({j, i});
        // warpAffine rounds sample positions to 1/32 pixel: up to 1/64 in x plus 2/64 in y.
        EXPECT_NEAR(roi.at<float>(i, j), p.x() + 2 * p.y(), 3.0 / 64 + 1e-3) << i << "," << j;
      }
    }
  }
}

TEST(CropRoi, EightBitRampIsSampledAtEveryRoiPixelCentreInAndAroundTheFrame) {
  // On a ramp of slope <= 1 per pixel, the 8-bit path is the exact bilinear value up to its rounding (0.5) and its
  // 1/64 pixel position quantisation; the pad value enters as pixels outside the frame. The warp, within its 1/32.
  const cv::Mat ramp = ramp_rgb(200, 150);
  struct Case {
    double left, top, side;
    int size;
    const char* what;
  };
  const Case cases[] = {
      {20.3, 30.1, 50.0, 64, "inside, upscaled, sub-pixel offset"},
      {10.0, 5.0, 120.0, 64, "inside, downscaled"},
      {-0.5, -0.5, 150.0, 150, "the whole frame height, 1:1"},
      {3.77, 2.21, 140.0, 256, "inside, the node's size"},
      {-30.2, 40.6, 80.0, 64, "past the left edge"},
      {150.4, 100.9, 90.0, 100, "past the right and bottom edges"},
      {-20.0, -20.0, 250.0, 128, "around the whole frame"},
      {-300.0, -300.0, 50.0, 32, "wholly outside"},
      {60.0, 60.0, 3.0, 256, "a tiny square, strongly upscaled"},
  };
  for (const Case& c : cases) {
    const RoiGeometry g = RoiGeometry::from_square(c.left, c.top, c.side, c.size);
    const cv::Mat roi = crop_roi(ramp, g, 77.0);
    ASSERT_EQ(roi.size(), cv::Size(c.size, c.size)) << c.what;
    ASSERT_EQ(roi.type(), CV_8UC3) << c.what;
    EXPECT_LE(worst_excess(ramp, g, roi, 77.0, 1.0 / 64), 0.0) << c.what;
    EXPECT_LE(worst_excess(ramp, g, crop_roi_warp(ramp, g, 77.0), 77.0, 1.0 / 32), 0.0) << c.what;
  }
}

TEST(CropRoi, EightBitTextureMatchesTheReferenceAndTheWarp) {
  // Random texture (slopes up to 255 per pixel): position quantisation shows, 1/64 px for this path and 1/32 for the
  // warp's; the two agree within both.
  cv::Mat texture(90, 160, CV_8UC3);
  cv::randu(texture, 0, 255);
  cv::Mat gray(90, 160, CV_8UC1);
  cv::randu(gray, 0, 255);
  for (const cv::Mat& image : {texture, gray}) {
    for (const RoiGeometry& g : {RoiGeometry::from_square(12.34, 5.67, 70.5, 256),
                                 RoiGeometry::from_square(-15.1, 40.2, 61.3, 128),
                                 RoiGeometry::from_square(30.9, 1.1, 120.2, 64)}) {
      const cv::Mat roi = crop_roi(image, g, 5.0);
      EXPECT_LE(worst_excess(image, g, roi, 5.0, 1.0 / 64), 0.0);
      EXPECT_LE(cv::norm(roi, crop_roi_warp(image, g, 5.0), cv::NORM_INF), 1 + 2 * 255.0 / 128 + 2 * 255.0 / 64);
    }
  }
}

TEST(CropRoi, PadsWhatLiesOutsideTheImage) {
  cv::Mat image(40, 60, CV_8UC3, cv::Scalar(10, 20, 30));
  const RoiGeometry g = RoiGeometry::from_square(-20.5, -10.5, 40.0, 20);  // left 10 columns, top 5 rows outside
  for (const cv::Mat& roi : {crop_roi(image, g, 77.0), crop_roi_warp(image, g, 77.0)}) {
    ASSERT_EQ(roi.type(), CV_8UC3);
    EXPECT_EQ(roi.at<cv::Vec3b>(0, 0), cv::Vec3b(77, 77, 77));
    EXPECT_EQ(roi.at<cv::Vec3b>(19, 3), cv::Vec3b(77, 77, 77));
    EXPECT_EQ(roi.at<cv::Vec3b>(15, 15), cv::Vec3b(10, 20, 30));
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The node, driven through the SDK's test double of the executor's context.

class PoseToBboxNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One file per test process: ctest runs the tests of this binary in parallel processes.
    model_path_ = ::testing::TempDir() + "/pose_to_bbox_box_" + std::to_string(::getpid()) + ".ply";
    std::ofstream out(model_path_);
    out << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
    for (int k = 0; k < 8; ++k) {
      out << (k & 1 ? 245 : -245) << " " << (k & 2 ? 165 : -165) << " " << (k & 4 ? 182.5 : -182.5) << "\n";
    }
    out << "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
    out.close();

    ctx_.set_param("model", std::string(model_path_));
    ctx_.set_stamp_ns(kStamp);

    // Camera 0.3 m ahead of and 0.5 m above the base, looking along the robot's x: z_C = x_R, x_C = -y_R.
    T_R_C_.setIdentity();
    T_R_C_.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_R_C_.translation() << 0.3, 0.0, 0.5;
    T_W_R_ = Eigen::Translation3d(1.0, 2.0, 0.0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());

    frame_.pixels = cv::Mat(360, 640, CV_8UC3, cv::Scalar(10, 20, 30));
    auto& info = frame_.camera;
    info.set_width(640);
    info.set_height(360);
    info.set_fx(260.8335);
    info.set_fy(260.8335);
    info.set_cx(320.0);
    info.set_cy(180.0);
    *info.mutable_t_r_c() = pose_to_msg(T_R_C_, 0, "R", "C");
  }
  void TearDown() override { expect_outputs_carry_the_frame_stamp(); }

  // Every packet emitted since the last fire() (or in the whole test) carries the frame's timestamp.
  void expect_outputs_carry_the_frame_stamp() const {
    std::vector<int64_t> stamps;
    for (const auto& out : ctx_.outputs<msg::Roi>("roi")) stamps.push_back(out.first);
    for (const auto& out : ctx_.outputs<ImageFrame>("roi_image")) stamps.push_back(out.first);
    for (const auto& out : ctx_.outputs<msg::Pose>("prediction_camera")) stamps.push_back(out.first);
    for (int64_t stamp : stamps) EXPECT_EQ(stamp, ctx_.stamp_ns()) << "outputs carry the frame's timestamp";
  }

  // Fires the node with the object at T_C_O (the test's ground truth, turned into the world prediction).
  Status fire(const Eigen::Isometry3d& T_C_O) {
    expect_outputs_carry_the_frame_stamp();
    ctx_.clear_outputs();
    ctx_.set_input("image", frame_, kStamp);
    ctx_.set_input("prediction", pose_to_msg(T_W_R_ * T_R_C_ * T_C_O, 0, "W", "O"), kStamp - 5'000'000);
    ctx_.set_input("robot_pose", pose_to_msg(T_W_R_, 0, "W", "R"), kStamp);
    return node_.process(ctx_);
  }

  // The expected RoI, computed independently with cv::projectPoints.
  RoiGeometry expected_roi(const Eigen::Isometry3d& T_C_O, double pad_ratio, int size) {
    std::vector<cv::Point3d> corners;
    for (int k = 0; k < 8; ++k) {
      corners.emplace_back(k & 1 ? 0.245 : -0.245, k & 2 ? 0.165 : -0.165, k & 4 ? 0.1825 : -0.1825);
    }
    cv::Mat R, rvec, tvec;
    cv::eigen2cv(Eigen::Matrix3d(T_C_O.rotation()), R);
    cv::Rodrigues(R, rvec);
    cv::eigen2cv(Eigen::Vector3d(T_C_O.translation()), tvec);
    const cv::Matx33d K(260.8335, 0, 320, 0, 260.8335, 180, 0, 0, 1);
    std::vector<cv::Point2d> uv;
    cv::projectPoints(corners, rvec, tvec, K, cv::noArray(), uv);
    double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
    for (const auto& p : uv) {
      u_min = std::min(u_min, p.x), u_max = std::max(u_max, p.x);
      v_min = std::min(v_min, p.y), v_max = std::max(v_max, p.y);
    }
    const double side = std::max(u_max - u_min, v_max - v_min) * pad_ratio;
    return RoiGeometry::from_square(0.5 * (u_min + u_max) - side / 2, 0.5 * (v_min + v_max) - side / 2, side, size);
  }

  static constexpr int64_t kStamp = 2'000'000'000;
  PoseToBboxNode node_;
  FakeProcessContext ctx_{node_, "roi"};
  std::string model_path_;
  Eigen::Isometry3d T_R_C_, T_W_R_;
  ImageFrame frame_;
};

TEST_F(PoseToBboxNodeTest, DeclaresThePortsOfTheInterface) {
  const NodeContract& c = node_.contract();
  ASSERT_EQ(c.inputs.size(), 3u);
  EXPECT_EQ(c.find_input("prediction")->type.name, "pushflow.msg.Pose");
  EXPECT_EQ(c.find_input("image")->type.name, "pushflow.ImageFrame");
  EXPECT_EQ(c.find_input("robot_pose")->type.name, "pushflow.msg.Pose");
  EXPECT_EQ(c.find_output("roi")->type.name, "pushflow.msg.Roi");
  EXPECT_EQ(c.find_output("roi_image")->type.name, "pushflow.ImageFrame");
  EXPECT_EQ(c.find_output("prediction_camera")->type.name, "pushflow.msg.Pose");
  EXPECT_EQ(std::get<double>(c.find_param("pad_ratio")->default_value), 1.5);
  EXPECT_EQ(std::get<int64_t>(c.find_param("size")->default_value), 256);
  EXPECT_EQ(c.find_input("prediction")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_FALSE(c.find_input("prediction")->wiring.interpolate);
  EXPECT_TRUE(c.find_input("robot_pose")->wiring.interpolate);
  EXPECT_FALSE(c.is_source);
}

TEST_F(PoseToBboxNodeTest, RoiMatchesAnIndependentProjectionThroughTheFrameChain) {
  ASSERT_TRUE(node_.open(ctx_).ok()) << ctx_.log_text();
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.1, 0.15, 1.3) *
                                  Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(fire(T_C_O).ok()) << ctx_.log_text();

  const msg::Roi* roi = ctx_.last_output<msg::Roi>("roi");
  ASSERT_NE(roi, nullptr);
  EXPECT_TRUE(roi->valid()) << roi->status();
  EXPECT_EQ(roi->header().stamp_ns(), kStamp);
  const RoiGeometry expected = expected_roi(T_C_O, 1.5, 256);
  EXPECT_NEAR(roi->x0(), expected.x0, 1e-6);
  EXPECT_NEAR(roi->y0(), expected.y0, 1e-6);
  EXPECT_NEAR(roi->scale(), expected.scale, 1e-9);
  EXPECT_EQ(roi->size(), 256u);

  const msg::Pose* predicted = ctx_.last_output<msg::Pose>("prediction_camera");
  ASSERT_NE(predicted, nullptr);
  EXPECT_NEAR(predicted->position().x(), 0.1, 1e-9);
  EXPECT_NEAR(predicted->position().z(), 1.3, 1e-9);
  Eigen::Isometry3d back;
  ASSERT_TRUE(pose_from_msg(*predicted, "test", &back).ok());
  EXPECT_TRUE(back.rotation().isApprox(T_C_O.rotation(), 1e-9));

  const ImageFrame* image = ctx_.last_output<ImageFrame>("roi_image");
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->pixels.size(), cv::Size(256, 256));
  EXPECT_EQ(image->pixels.type(), CV_8UC3);
  EXPECT_EQ(image->pixels.at<cv::Vec3b>(128, 128), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(image->camera.fx(), 260.8335);  // the full image's camera
}

TEST_F(PoseToBboxNodeTest, PadRatioAndSizeParametersApply) {
  ctx_.set_param("pad_ratio", 2.0);
  ctx_.set_param("size", int64_t{128});
  ASSERT_TRUE(node_.open(ctx_).ok());
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.0, 0.1, 1.0) * Eigen::Isometry3d::Identity();
  ASSERT_TRUE(fire(T_C_O).ok());
  const msg::Roi* roi = ctx_.last_output<msg::Roi>("roi");
  const RoiGeometry expected = expected_roi(T_C_O, 2.0, 128);
  EXPECT_NEAR(roi->scale(), expected.scale, 1e-9);
  EXPECT_EQ(ctx_.last_output<ImageFrame>("roi_image")->pixels.cols, 128);
}

TEST_F(PoseToBboxNodeTest, PartlyOutsideTheImageIsPaddedWithThePadValue) {
  ctx_.set_param("pad_value", 77.0);
  ASSERT_TRUE(node_.open(ctx_).ok());
  // Centre 0.9 m left of the optical axis at 1.2 m: u ~ 125 px, RoI reaches past the left edge.
  ASSERT_TRUE(fire(Eigen::Translation3d(-0.9, 0.0, 1.2) * Eigen::Isometry3d::Identity()).ok());
  const msg::Roi* roi = ctx_.last_output<msg::Roi>("roi");
  ASSERT_TRUE(roi->valid());
  EXPECT_LT(roi->x0(), -0.5);
  const ImageFrame* image = ctx_.last_output<ImageFrame>("roi_image");
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->pixels.at<cv::Vec3b>(128, 0), cv::Vec3b(77, 77, 77));
  EXPECT_EQ(image->pixels.at<cv::Vec3b>(128, 255), cv::Vec3b(10, 20, 30));
}

TEST_F(PoseToBboxNodeTest, BehindTheCameraGivesAnInvalidRoiAndNoImage) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  ASSERT_TRUE(fire(Eigen::Translation3d(0.0, 0.0, -2.0) * Eigen::Isometry3d::Identity()).ok());
  const msg::Roi* roi = ctx_.last_output<msg::Roi>("roi");
  ASSERT_NE(roi, nullptr);
  EXPECT_FALSE(roi->valid());
  EXPECT_NE(roi->status().find("behind the camera"), std::string::npos);
  EXPECT_EQ(ctx_.last_output<ImageFrame>("roi_image"), nullptr);
  EXPECT_NE(ctx_.last_output<msg::Pose>("prediction_camera"), nullptr);  // the transform is still meaningful
  EXPECT_NE(ctx_.log_text().find("behind the camera"), std::string::npos);
}

TEST_F(PoseToBboxNodeTest, PartlyBehindTheCameraIsCutAtTheNearPlane) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  // The box centre 0.1 m in front of the camera: its far half is in front of the 0.05 m near plane.
  ASSERT_TRUE(fire(Eigen::Translation3d(0.0, 0.0, 0.1) * Eigen::Isometry3d::Identity()).ok());
  const msg::Roi* roi = ctx_.last_output<msg::Roi>("roi");
  ASSERT_TRUE(roi->valid());
  EXPECT_NE(roi->status().find("near plane"), std::string::npos);
  EXPECT_NE(ctx_.last_output<ImageFrame>("roi_image"), nullptr);
}

TEST_F(PoseToBboxNodeTest, WhollyOutsideTheImageGivesAnInvalidRoiAndCountsIt) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(fire(Eigen::Translation3d(5.0, 0.0, 1.5) * Eigen::Isometry3d::Identity()).ok());
    const msg::Roi* roi = ctx_.last_output<msg::Roi>("roi");
    ASSERT_NE(roi, nullptr);
    EXPECT_FALSE(roi->valid());
    EXPECT_NE(roi->status().find("outside the image"), std::string::npos);
    EXPECT_EQ(ctx_.last_output<ImageFrame>("roi_image"), nullptr);
  }
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_NE(ctx_.log_text().find("5 frames, 0 RoIs"), std::string::npos) << ctx_.log_text();
  EXPECT_NE(ctx_.log_text().find("5 outside the image"), std::string::npos) << ctx_.log_text();
}

TEST_F(PoseToBboxNodeTest, MissingInputsGiveAnInvalidRoi) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  ctx_.set_input("image", frame_, kStamp);
  ctx_.set_input("prediction", pose_to_msg(T_W_R_, 0, "W", "O"), kStamp);
  ctx_.clear_input("robot_pose");
  ASSERT_TRUE(node_.process(ctx_).ok());
  EXPECT_FALSE(ctx_.last_output<msg::Roi>("roi")->valid());
  EXPECT_NE(ctx_.last_output<msg::Roi>("roi")->status().find("no robot pose"), std::string::npos);
  ctx_.clear_input("prediction");
  ASSERT_TRUE(node_.process(ctx_).ok());
  EXPECT_NE(ctx_.last_output<msg::Roi>("roi")->status().find("no prediction"), std::string::npos);
}

TEST_F(PoseToBboxNodeTest, MalformedDataIsAnErrorStatusNotACrash) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  frame_.camera.mutable_t_r_c()->mutable_orientation()->set_w(0.0);
  frame_.camera.mutable_t_r_c()->mutable_orientation()->set_x(0.0);
  frame_.camera.mutable_t_r_c()->mutable_orientation()->set_y(0.0);
  frame_.camera.mutable_t_r_c()->mutable_orientation()->set_z(0.0);
  const Status status = fire(Eigen::Translation3d(0.0, 0.0, 1.5) * Eigen::Isometry3d::Identity());
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("T_R_C"), std::string::npos) << status.message();
  EXPECT_FALSE(ctx_.last_output<msg::Roi>("roi")->valid());

  SetUp();
  frame_.camera.set_fx(0.0);
  EXPECT_FALSE(fire(Eigen::Translation3d(0.0, 0.0, 1.5) * Eigen::Isometry3d::Identity()).ok());
}

TEST_F(PoseToBboxNodeTest, DefaultModelIsTheShippedBox) {
  ctx_.set_param("model", std::string("obj_000001.ply"));  // the default: the shared asset
  const Status status = node_.open(ctx_);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_NE(ctx_.log_text().find("0.490 x 0.330 x 0.365 m"), std::string::npos) << ctx_.log_text();
}

TEST_F(PoseToBboxNodeTest, OpenNamesAMissingModel) {
  ctx_.set_param("model", std::string("no/such/model.ply"));
  const Status status = node_.open(ctx_);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no/such/model.ply"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace pushflow::pose_to_bbox
