// CameraRenderer: a rendered silhouette sits where K (counted from pixel centres) projects it, the box mask agrees
// with the box projected through K and T_R_C, depth is metric, RGB is in RGB order, renders are repeatable, a scene appearance changes the RGB only; the seeded appearance randomizer and the
// seeded image degradations.

#include <sim/camera_renderer.h>
#include <sim/degradations.h>
#include <sim/push_world.h>
#include <sim/render_randomization.h>
#include <sim/seeded_random.h>
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::sim {
namespace {

class CameraRendererTest : public ::testing::Test {
 protected:
  // The world rendered; fixtures below change its camera.
  virtual PushWorldConfig config() const { return PushWorldConfig(); }

  void SetUp() override {
    Status s = PushWorld::create(config(), &world_);
    ASSERT_TRUE(s.ok()) << s.message();
    world_->reset(1);
    s = CameraRenderer::create(*world_, &renderer_);
    ASSERT_TRUE(s.ok()) << s.message();
  }

  // Pixel coordinates of a point in W, counted from pixel centres: pixel (c, r) covers [c - 0.5, c + 0.5) x ...
  Eigen::Vector3d project(const Eigen::Vector3d& p_W) const {
    const Eigen::Isometry3d T_C_W = (world_->T_W_R() * world_->T_R_C()).inverse();
    const Eigen::Vector3d p_C = T_C_W * p_W;
    const Eigen::Vector3d uvw = world_->intrinsics().K() * p_C;
    return {uvw.x() / uvw.z(), uvw.y() / uvw.z(), p_C.z()};
  }


double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

  // Over random poses with the box in view, the mask's bounding box agrees with the box corners projected through
  // world_->intrinsics() to the pixel, with at least `min_iou`.
  void expect_mask_matches_projected_corners(double min_iou = 0.95);
  // Depth at pixels below the horizon is the z_C of the floor point seen through the pixel's centre by K.
  void expect_depth_metric_through_K();
  // The box's rendered silhouette has its centroid where the silhouette projected through K and sampled at the pixel
  // centres has it, within `tolerance_px`, and the two differ only along the outline.
  void expect_silhouette_centroid_at_its_projection(double tolerance_px);

  std::unique_ptr<PushWorld> world_;
  std::unique_ptr<CameraRenderer> renderer_;
};

// The thesis camera's principal point, off the centre, at 640x360: cx 315.6, cy 181.6.
class OffCentreCameraRendererTest : public CameraRendererTest {
 protected:
  PushWorldConfig config() const override {
    PushWorldConfig c;
    c.camera.fx_px = c.camera.fy_px = 260.8335;
    // The ZED's K at half its resolution: pixel centres count from 0, so the edge-based (c + 0.5) halves.
    c.camera.cx_px = (631.222 + 0.5) / 2 - 0.5;
    c.camera.cy_px = (363.208 + 0.5) / 2 - 0.5;
    return c;
  }
};

// Non-square pixels (fx != fy) and a principal point far from the centre.
class NonSquarePixelCameraRendererTest : public CameraRendererTest {
 protected:
  PushWorldConfig config() const override {
    PushWorldConfig c;
    c.camera.fx_px = 300.0;
    c.camera.fy_px = 250.0;
    c.camera.cx_px = 340.0;
    c.camera.cy_px = 160.0;
    return c;
  }
};

TEST_F(CameraRendererTest, BoxMaskMatchesProjectedCornersOverRandomPoses) { expect_mask_matches_projected_corners(); }

TEST_F(OffCentreCameraRendererTest, BoxMaskMatchesProjectedCornersThroughFullK) {
  const camera::PinholeCamera k = world_->intrinsics();
  EXPECT_NEAR(k.cx, 315.361, 1e-9);
  EXPECT_NEAR(k.cy, 181.354, 1e-9);
  expect_mask_matches_projected_corners();
}

TEST_F(NonSquarePixelCameraRendererTest, BoxMaskMatchesProjectedCornersThroughFullK) {
  const camera::PinholeCamera k = world_->intrinsics();
  EXPECT_DOUBLE_EQ(k.fx, 300.0);
  EXPECT_DOUBLE_EQ(k.fy, 250.0);
  RenderedFrame frame;
  ASSERT_TRUE(renderer_->render(*world_, {true, true, true}, &frame).ok());
  EXPECT_EQ(frame.rgb.size(), cv::Size(640, 360));
  EXPECT_EQ(frame.depth.size(), cv::Size(640, 360));
  EXPECT_EQ(frame.mask.size(), cv::Size(640, 360));
  // The rows are resampled (nearest for the mask): a small box may gain or lose a row at each edge.
  expect_mask_matches_projected_corners(/*min_iou=*/0.93);
}

void CameraRendererTest::expect_mask_matches_projected_corners(double min_iou) {
  const camera::PinholeCamera k = world_->intrinsics();
  const Eigen::Vector3d half = world_->config().box.size_m / 2;
  // The bumper's top front edge: the box must be seen above it, i.e. not occluded.
  const double bumper_row = project(world_->T_W_R() * Eigen::Vector3d(0.495, 0, 0.30)).y();
  SeededRandom random(7);
  int checked = 0;
  double worst = 1.0;
  for (int attempt = 0; attempt < 200 && checked < 25; ++attempt) {
    RobotPlanarState robot;
    robot.theta = random.uniform(-M_PI, M_PI);
    ObjectPlanarState box;
    const double ahead = random.uniform(1.2, 2.8), aside = random.uniform(-0.8, 0.8);
    box.x = ahead * std::cos(robot.theta) - aside * std::sin(robot.theta);
    box.y = ahead * std::sin(robot.theta) + aside * std::cos(robot.theta);
    box.theta = random.uniform(-M_PI, M_PI);
    world_->teleport(robot, box);
    cv::Rect2d projected;
    bool in_view = true;
    double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c_O((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                (corner & 4 ? 1 : -1) * half.z());
      const Eigen::Vector3d uvz = project(world_->T_W_O() * c_O);
      in_view = in_view && uvz.z() > 0.1 && uvz.x() > 2 && uvz.x() < k.width - 2 && uvz.y() > 2 &&
                uvz.y() < bumper_row - 2;
      u0 = std::min(u0, uvz.x()), u1 = std::max(u1, uvz.x());
      v0 = std::min(v0, uvz.y()), v1 = std::max(v1, uvz.y());
    }
    if (!in_view) continue;
    RenderedFrame frame;
    ASSERT_TRUE(renderer_->render(*world_, {false, false, true}, &frame).ok());
    ASSERT_EQ(frame.mask.type(), CV_8UC1);
    const cv::Rect mask_box = cv::boundingRect(frame.mask);
    ASSERT_GT(mask_box.area(), 0) << "box not rendered at attempt " << attempt;
    // The mask's pixels cover [x - 0.5, x + width - 0.5) x [y - 0.5, y + height - 0.5).
    const cv::Rect2d mask_area(mask_box.x - 0.5, mask_box.y - 0.5, mask_box.width, mask_box.height);
    const double score = iou(cv::Rect2d(u0, v0, u1 - u0, v1 - v0), mask_area);
    EXPECT_GE(score, min_iou) << "attempt " << attempt << ": projected [" << u0 << ", " << v0 << ", " << u1 << ", " << v1
                           << "] vs mask " << mask_box;
    // Corner-level agreement, in pixels.
    EXPECT_NEAR(mask_area.x, u0, 1.5);
    EXPECT_NEAR(mask_area.x + mask_area.width, u1, 1.5);
    EXPECT_NEAR(mask_area.y, v0, 1.5);
    EXPECT_NEAR(mask_area.y + mask_area.height, v1, 1.5);
    worst = std::min(worst, score);
    ++checked;
  }
  EXPECT_GE(checked, 20) << "too few random poses had the box fully in view";
  ::testing::Test::RecordProperty("worst_iou", std::to_string(worst));
}

// A half-pixel disagreement between the renderer and K moves the centroid by half a pixel.
TEST_F(CameraRendererTest, RendersAPointAtItsProjection) { expect_silhouette_centroid_at_its_projection(0.05); }
TEST_F(OffCentreCameraRendererTest, RendersAPointAtItsProjection) { expect_silhouette_centroid_at_its_projection(0.05); }
TEST_F(NonSquarePixelCameraRendererTest, RendersAPointAtItsProjection) {
  expect_silhouette_centroid_at_its_projection(0.05);
}

void CameraRendererTest::expect_silhouette_centroid_at_its_projection(double tolerance_px) {
  const camera::PinholeCamera k = world_->intrinsics();
  const Eigen::Vector3d half = world_->config().box.size_m / 2;
  int checked = 0;
  for (const double yaw : {0.0, 0.4, -0.7}) {
    for (const double aside : {-0.25, 0.0, 0.3}) {
      RobotPlanarState robot;
      ObjectPlanarState box;
      box.x = 1.3;
      box.y = aside;
      box.theta = yaw;
      world_->teleport(robot, box);
      // The silhouette of a convex box is the convex hull of its projected corners; its centroid is the exact one of
      // that polygon, which OpenCV's contour moments give.
      std::vector<cv::Point2f> corners;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d c_O((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                  (corner & 4 ? 1 : -1) * half.z());
        const Eigen::Vector3d uvz = project(world_->T_W_O() * c_O);
        corners.emplace_back(static_cast<float>(uvz.x()), static_cast<float>(uvz.y()));
      }
      std::vector<cv::Point2f> hull;
      cv::convexHull(corners, hull);
      // The projected silhouette sampled as a rasterizer samples it: pixel (c, r) is in when its sample point is
      // inside, the pixel's centre (c, r), or with fx != fy the centre of the drawn row it was resampled from
      // (the nearest; at a tie OpenCV takes the upper one, so the drawn rows are resampled here the same way).
      const int drawn_rows = world_->config().camera.render_height_px();
      const double drawn_rows_per_row = static_cast<double>(drawn_rows) / k.height;
      cv::Mat drawn_row_of(drawn_rows, 1, CV_32FC1);
      for (int drawn = 0; drawn < drawn_rows; ++drawn) drawn_row_of.at<float>(drawn) = static_cast<float>(drawn);
      cv::resize(drawn_row_of, drawn_row_of, cv::Size(1, k.height), 0, 0, cv::INTER_NEAREST_EXACT);
      cv::Mat projected = cv::Mat::zeros(k.height, k.width, CV_8UC1);
      for (int row = 0; row < k.height; ++row) {
        const double sample_v = (drawn_row_of.at<float>(row) + 0.5) / drawn_rows_per_row - 0.5;
        for (int col = 0; col < k.width; ++col)
          if (cv::pointPolygonTest(hull, cv::Point2f(col, static_cast<float>(sample_v)), false) > 0)
            projected.at<unsigned char>(row, col) = 255;
      }
      RenderedFrame frame;
      ASSERT_TRUE(renderer_->render(*world_, {false, false, true}, &frame).ok());
      // Binary image moments put pixel (c, r) at (c, r): they count from pixel centres, as K does.
      const cv::Moments rendered = cv::moments(frame.mask, /*binaryImage=*/true);
      const cv::Moments expected = cv::moments(projected, /*binaryImage=*/true);
      ASSERT_GT(expected.m00, 5000) << "yaw " << yaw << ", aside " << aside << ": box too small or out of view";
      ASSERT_GT(rendered.m00, 0) << "yaw " << yaw << ", aside " << aside << ": box not rendered";
      EXPECT_NEAR(rendered.m10 / rendered.m00, expected.m10 / expected.m00, tolerance_px)
          << "yaw " << yaw << ", aside " << aside;
      EXPECT_NEAR(rendered.m01 / rendered.m00, expected.m01 / expected.m00, tolerance_px)
          << "yaw " << yaw << ", aside " << aside;
      // Pixel for pixel: only pixels whose centre lies on the outline (to float rounding) may differ.
      cv::Mat differ;
      cv::bitwise_xor(frame.mask, projected, differ);
      EXPECT_LE(cv::countNonZero(differ), 0.002 * expected.m00) << "yaw " << yaw << ", aside " << aside;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
}

TEST_F(CameraRendererTest, DepthIsMetricAlongTheOpticalAxis) { expect_depth_metric_through_K(); }
TEST_F(NonSquarePixelCameraRendererTest, DepthIsMetricThroughFullK) { expect_depth_metric_through_K(); }

void CameraRendererTest::expect_depth_metric_through_K() {
  // A renderer made before the world's first trial, as sim_world makes it: the trial's physics (mj_setConst) moves
  // the model's depth planes after that.
  renderer_.reset();
  ASSERT_TRUE(PushWorld::create(config(), &world_).ok());
  ASSERT_TRUE(CameraRenderer::create(*world_, &renderer_).ok());
  world_->reset(1);
  RobotPlanarState robot;
  ObjectPlanarState far_box;
  far_box.x = -30;  // behind the robot: the view shows only floor and bumper
  world_->teleport(robot, far_box);
  // Depth alone, and with the RGB image and the mask of the same render (the passes it may be read from).
  for (const RenderRequest& request : {RenderRequest{false, true, false}, RenderRequest{true, true, false},
                                       RenderRequest{true, true, true}, RenderRequest{false, true, true}}) {
    SCOPED_TRACE("rgb " + std::to_string(request.rgb) + ", mask " + std::to_string(request.mask));
    RenderedFrame frame;
    ASSERT_TRUE(renderer_->render(*world_, request, &frame).ok());
    ASSERT_EQ(frame.depth.type(), CV_32FC1);
    const camera::PinholeCamera k = world_->intrinsics();
    const Eigen::Isometry3d T_W_C = world_->T_W_R() * world_->T_R_C();
    int checked = 0;
    for (int row = 100; row < 240; row += 20) {
      for (int col = 20; col < k.width - 20; col += 60) {
        // The floor point seen through this pixel's centre: its z_C is the expected depth.
        const Eigen::Vector3d ray_C((col - k.cx) / k.fx, (row - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d ray_W = T_W_C.linear() * ray_C;
        ASSERT_LT(ray_W.z(), 0);
        const double expected = -T_W_C.translation().z() / ray_W.z();
        EXPECT_NEAR(frame.depth.at<float>(row, col), expected, 0.005 * expected) << "pixel " << col << "," << row;
        ++checked;
      }
    }
    EXPECT_GT(checked, 50);
    // Above the horizon nothing is hit (the floor plane ends at 40 m).
    EXPECT_EQ(frame.depth.at<float>(0, k.width / 2), 0.0f);
  }
}

TEST_F(CameraRendererTest, RgbIsInRgbOrderAndRepeatable) {
  world_->reset(3);
  RenderedFrame a, b;
  ASSERT_TRUE(renderer_->render(*world_, {true, true, true}, &a).ok());
  ASSERT_TRUE(renderer_->render(*world_, {true, false, false}, &b).ok());
  ASSERT_EQ(a.rgb.type(), CV_8UC3);
  ASSERT_EQ(a.rgb.size(), cv::Size(640, 360));
  EXPECT_EQ(cv::norm(a.rgb, b.rgb, cv::NORM_INF), 0.0);
  // The cardboard in the mask is clearly more red than blue.
  ASSERT_GT(cv::countNonZero(a.mask), 2000);
  const cv::Scalar mean = cv::mean(a.rgb, a.mask);
  EXPECT_GT(mean[0], mean[2] + 30) << "mean RGB in the box mask " << mean;
  // The box sits right in front of the robot: its depth is well under 1.5 m.
  double min_depth, max_depth;
  cv::minMaxLoc(a.depth, &min_depth, &max_depth, nullptr, nullptr, a.mask);
  EXPECT_GT(min_depth, 0.2);
  EXPECT_LT(max_depth, 1.5);
}

// Every part of a scene appearance on at once, each well away from the model's own look.
SceneAppearance strong_appearance() {
  SceneAppearance a;
  a.floor_tint_rgb = Eigen::Vector3f(0.9f, 0.5f, 0.2f);
  a.floor_texrepeat_scale = 3.0f;
  a.sun_direction_W = Eigen::Vector3f(-0.5f, 0.3f, -0.81f).normalized();
  a.sun_diffuse = 0.85f;
  a.headlight_ambient = 0.15f;
  return a;
}

TEST_F(CameraRendererTest, AppearanceChangesTheRgbButNotMaskOrDepth) {
  world_->reset(3);
  RenderedFrame plain, neutral, varied, again;
  ASSERT_TRUE(renderer_->render(*world_, {true, true, true}, &plain).ok());
  const SceneAppearance nothing_set;
  RenderRequest request{true, true, true};
  request.appearance = &nothing_set;
  ASSERT_TRUE(renderer_->render(*world_, request, &neutral).ok());
  EXPECT_EQ(cv::norm(plain.rgb, neutral.rgb, cv::NORM_INF), 0.0);  // unset parts keep the model's look exactly

  const SceneAppearance strong = strong_appearance();
  request.appearance = &strong;
  ASSERT_TRUE(renderer_->render(*world_, request, &varied).ok());
  EXPECT_GT(cv::norm(plain.rgb, varied.rgb, cv::NORM_L1) / plain.rgb.total(), 20.0);
  EXPECT_EQ(cv::norm(plain.mask, varied.mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(plain.depth, varied.depth, cv::NORM_INF), 0.0);
  // The tint is orange: the floor (bottom rows, outside the box) is now clearly redder than blue.
  cv::Mat floor_only;
  cv::bitwise_not(varied.mask, floor_only);
  const cv::Scalar floor_mean = cv::mean(varied.rgb, floor_only);
  EXPECT_GT(floor_mean[0], floor_mean[2] + 20) << floor_mean;

  // Nothing is left behind in the model: the next plain render is the first one.
  ASSERT_TRUE(renderer_->render(*world_, {true, true, true}, &again).ok());
  EXPECT_EQ(cv::norm(plain.rgb, again.rgb, cv::NORM_INF), 0.0);
}

TEST_F(CameraRendererTest, EachAppearancePartChangesTheImage) {
  world_->reset(3);
  RenderedFrame plain;
  ASSERT_TRUE(renderer_->render(*world_, {true, false, false}, &plain).ok());
  const SceneAppearance strong = strong_appearance();
  for (int part = 0; part < 5; ++part) {
    SceneAppearance one;
    if (part == 0) one.floor_tint_rgb = strong.floor_tint_rgb;
    if (part == 1) one.floor_texrepeat_scale = strong.floor_texrepeat_scale;
    if (part == 2) one.sun_direction_W = strong.sun_direction_W;
    if (part == 3) one.sun_diffuse = strong.sun_diffuse;
    if (part == 4) one.headlight_ambient = strong.headlight_ambient;
    RenderRequest request;
    request.appearance = &one;
    RenderedFrame frame;
    ASSERT_TRUE(renderer_->render(*world_, request, &frame).ok());
    EXPECT_GT(cv::norm(plain.rgb, frame.rgb, cv::NORM_L1) / plain.rgb.total(), 2.0) << "part " << part;
  }
}

TEST(RenderRandomizer, OffByDefaultSeededAndWithinItsRanges) {
  RenderRandomizationConfig off;
  ASSERT_TRUE(off.validate().ok());
  EXPECT_FALSE(off.enabled());
  const SceneAppearance none = RenderRandomizer(off, 1).draw();
  EXPECT_FALSE(none.floor_tint_rgb || none.floor_texrepeat_scale || none.sun_direction_W || none.sun_diffuse ||
               none.headlight_ambient);

  RenderRandomizationConfig c;
  c.floor_tint_brightness = {0.5, 1.0};
  c.floor_tint_saturation = {0.0, 0.6};
  c.floor_texrepeat_scale = {0.5, 2.0};
  c.light_cone_deg = 40;
  c.light_diffuse = UniformRange{0.3, 0.9};
  c.ambient_light = UniformRange{0.15, 0.5};
  ASSERT_TRUE(c.validate().ok());
  EXPECT_TRUE(c.enabled());
  RenderRandomizer a(c, 21), b(c, 21), other(c, 22);
  double widest_cone_deg = 0;
  for (int i = 0; i < 500; ++i) {
    const SceneAppearance x = a.draw(), y = b.draw(), z = other.draw();
    ASSERT_TRUE(x.floor_tint_rgb && x.floor_texrepeat_scale && x.sun_direction_W && x.sun_diffuse &&
                x.headlight_ambient);
    EXPECT_EQ(*x.floor_tint_rgb, *y.floor_tint_rgb);
    EXPECT_EQ(*x.sun_direction_W, *y.sun_direction_W);
    EXPECT_EQ(*x.headlight_ambient, *y.headlight_ambient);
    EXPECT_NE(*x.sun_diffuse, *z.sun_diffuse);
    // HSV: the largest channel is the brightness, the smallest brightness * (1 - saturation).
    const float value = x.floor_tint_rgb->maxCoeff(), low = x.floor_tint_rgb->minCoeff();
    EXPECT_GE(value, 0.5f - 1e-6f);
    EXPECT_LE(value, 1.0f + 1e-6f);
    EXPECT_GE(low, value * (1.0f - 0.6f) - 1e-5f);
    EXPECT_GE(*x.floor_texrepeat_scale, 0.5f);
    EXPECT_LE(*x.floor_texrepeat_scale, 2.0f);
    EXPECT_NEAR(x.sun_direction_W->norm(), 1.0f, 1e-5f);
    const double cone_deg = std::acos(-x.sun_direction_W->z()) * 180.0 / M_PI;
    EXPECT_LE(cone_deg, 40.0 + 1e-3);
    widest_cone_deg = std::max(widest_cone_deg, cone_deg);
    EXPECT_GE(*x.sun_diffuse, 0.3f);
    EXPECT_LE(*x.sun_diffuse, 0.9f);
    EXPECT_GE(*x.headlight_ambient, 0.15f);
    EXPECT_LE(*x.headlight_ambient, 0.5f);
  }
  EXPECT_GT(widest_cone_deg, 35.0);  // the whole cone is used
}

TEST(RenderRandomizer, HueSaturationValueToRgb) {
  EXPECT_TRUE(hsv_to_rgb(0.0, 1.0, 1.0).isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(hsv_to_rgb(1.0 / 3, 1.0, 1.0).isApprox(Eigen::Vector3f(0, 1, 0)));
  EXPECT_TRUE(hsv_to_rgb(2.0 / 3, 1.0, 0.5).isApprox(Eigen::Vector3f(0, 0, 0.5)));
  EXPECT_TRUE(hsv_to_rgb(1.0 / 12, 1.0, 1.0).isApprox(Eigen::Vector3f(1, 0.5, 0)));  // orange
  EXPECT_TRUE(hsv_to_rgb(0.37, 0.0, 0.8).isApprox(Eigen::Vector3f(0.8f, 0.8f, 0.8f)));
}

TEST(RenderRandomizationConfig, BadRangesNameTheField) {
  const auto message = [](const RenderRandomizationConfig& c) {
    const Status s = c.validate();
    return s.ok() ? std::string("ok") : s.message();
  };
  RenderRandomizationConfig c;
  c.floor_tint_brightness = {0.9, 0.5};
  EXPECT_NE(message(c).find("floor_tint_brightness"), std::string::npos) << message(c);
  c = RenderRandomizationConfig();
  c.floor_tint_saturation = {0.0, 1.5};
  EXPECT_NE(message(c).find("floor_tint_saturation"), std::string::npos) << message(c);
  c = RenderRandomizationConfig();
  c.floor_texrepeat_scale = {0.0, 1.0};
  EXPECT_NE(message(c).find("floor_texrepeat_scale"), std::string::npos) << message(c);
  c = RenderRandomizationConfig();
  c.light_cone_deg = 95;
  EXPECT_NE(message(c).find("light_cone_deg"), std::string::npos) << message(c);
  c = RenderRandomizationConfig();
  c.light_diffuse = UniformRange{-0.1, 0.5};
  EXPECT_NE(message(c).find("light_diffuse"), std::string::npos) << message(c);
  c = RenderRandomizationConfig();
  c.ambient_light = UniformRange{0.5, std::nan("")};
  EXPECT_NE(message(c).find("ambient_light"), std::string::npos) << message(c);
}

TEST(ImageDegrader, GaussianBlurAndNoiseRangesAreDrawnPerImage) {
  cv::Mat base(60, 80, CV_8UC3, cv::Scalar(100, 120, 140));
  cv::rectangle(base, cv::Rect(30, 10, 10, 40), cv::Scalar(250, 250, 250), cv::FILLED);
  ImageDegradationConfig blur;
  blur.blur_sigma_min_px = blur.blur_sigma_max_px = 1.5;
  ASSERT_TRUE(blur.validate().ok());
  ASSERT_TRUE(blur.enabled());
  cv::Mat e = base.clone();
  ImageDegrader(blur, 1).apply(&e, 0, 260);
  EXPECT_LT(e.at<cv::Vec3b>(30, 30)[0], 250);      // the bar's edge is softened...
  EXPECT_GT(e.at<cv::Vec3b>(30, 29)[0], 100 + 5);  // ...in every direction
  EXPECT_GT(e.at<cv::Vec3b>(9, 35)[0], 100 + 5);
  EXPECT_EQ(e.at<cv::Vec3b>(30, 5), base.at<cv::Vec3b>(30, 5));  // flat regions stay flat

  // A sigma range: each image gets its own sigma, so the measured noise varies from image to image.
  ImageDegradationConfig noisy;
  noisy.noise_sigma_min = 0;
  noisy.noise_sigma_max = 6;
  noisy.blur_sigma_min_px = 0;
  noisy.blur_sigma_max_px = 1.2;
  ASSERT_TRUE(noisy.validate().ok());
  ImageDegrader a(noisy, 5), b(noisy, 5);
  const cv::Mat flat(60, 80, CV_8UC3, cv::Scalar(128, 128, 128));
  double lowest = 1e9, highest = 0;
  for (int i = 0; i < 30; ++i) {
    cv::Mat x = flat.clone(), y = flat.clone();
    a.apply(&x, 0, 260);
    b.apply(&y, 0, 260);
    ASSERT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0);
    const double sigma = cv::norm(x, flat, cv::NORM_L2) / std::sqrt(double(flat.total() * 3));
    EXPECT_LT(sigma, 6.5);
    lowest = std::min(lowest, sigma), highest = std::max(highest, sigma);
  }
  EXPECT_LT(lowest, 2.0);
  EXPECT_GT(highest, 4.5);

  ImageDegradationConfig bad;
  bad.blur_sigma_min_px = 2;
  bad.blur_sigma_max_px = 1;
  ASSERT_FALSE(bad.validate().ok());
  EXPECT_NE(bad.validate().message().find("image_blur_sigma_px"), std::string::npos);
  bad = ImageDegradationConfig();
  bad.noise_sigma_min = -1;
  ASSERT_FALSE(bad.validate().ok());
  EXPECT_NE(bad.validate().message().find("image_noise_sigma"), std::string::npos);
}

TEST(ImageDegrader, IsSeededAndDoesWhatItSays) {
  cv::Mat base(60, 80, CV_8UC3, cv::Scalar(100, 120, 140));
  cv::rectangle(base, cv::Rect(30, 10, 10, 40), cv::Scalar(250, 250, 250), cv::FILLED);
  ImageDegradationConfig noisy;
  noisy.noise_sigma_min = noisy.noise_sigma_max = 5;
  ASSERT_TRUE(noisy.validate().ok());
  cv::Mat a = base.clone(), b = base.clone(), c = base.clone();
  ImageDegrader(noisy, 11).apply(&a, 0, 260);
  ImageDegrader(noisy, 11).apply(&b, 0, 260);
  ImageDegrader(noisy, 12).apply(&c, 0, 260);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  EXPECT_NEAR(cv::norm(a, base, cv::NORM_L2) / std::sqrt(double(base.total() * 3)), 5.0, 1.0);

  ImageDegradationConfig bright;
  bright.exposure_gain_min = bright.exposure_gain_max = 1.5;
  cv::Mat d = base.clone();
  ImageDegrader(bright, 1).apply(&d, 0, 260);
  EXPECT_EQ(d.at<cv::Vec3b>(0, 0), cv::Vec3b(150, 180, 210));

  ImageDegradationConfig blur;
  blur.motion_blur_exposure_s = 0.02;  // 260 px * 2 rad/s * 0.02 s = 10 px streak
  cv::Mat e = base.clone();
  ImageDegrader(blur, 1).apply(&e, 2.0, 260);
  EXPECT_LT(e.at<cv::Vec3b>(30, 35)[0], 250);     // the bright bar is smeared sideways...
  EXPECT_GT(e.at<cv::Vec3b>(30, 27)[0], 100 + 5);  // ...onto its neighbours
  EXPECT_EQ(e.at<cv::Vec3b>(5, 35), base.at<cv::Vec3b>(5, 35));  // not vertically

  ImageDegradationConfig bad;
  bad.exposure_gain_min = 2;
  bad.exposure_gain_max = 1;
  EXPECT_FALSE(bad.validate().ok());
}

TEST(PoseNoise, IsSeededWithTheConfiguredSpread) {
  PoseNoiseConfig config;
  config.position_sigma_m = 0.01;
  config.yaw_sigma_rad = 0.02;
  PoseNoise a(config, 5), b(config, 5);
  double sum_sq = 0;
  for (int i = 0; i < 2000; ++i) {
    ObjectPlanarState sa, sb;
    a.apply(&sa);
    b.apply(&sb);
    ASSERT_EQ(sa.x, sb.x);
    sum_sq += sa.x * sa.x;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / 2000), 0.01, 0.001);
}

}  // namespace
}  // namespace pushflow::sim

namespace pushflow::sim {
namespace {

// A world of a clutter preset (or none), its trial `seed` started, and a renderer for it.
struct ClutteredWorld {
  std::unique_ptr<PushWorld> world;
  std::unique_ptr<CameraRenderer> renderer;

  ClutteredWorld(const ClutterConfig& clutter, uint64_t seed) {
    PushWorldConfig config;
    config.clutter = clutter;
    config.episode.goal_xy_m = {4, 2};
    EXPECT_TRUE(PushWorld::create(config, &world).ok());
    world->reset(seed);
    EXPECT_TRUE(CameraRenderer::create(*world, &renderer).ok());
  }
  RenderedFrame render(bool mask = false) {
    RenderedFrame frame;
    EXPECT_TRUE(renderer->render(*world, {true, false, mask}, &frame).ok());
    return frame;
  }
};

ClutterConfig preset(const std::string& name) {
  ClutterConfig c;
  EXPECT_TRUE(clutter_preset(name, &c));
  return c;
}

TEST(Clutter, PresetsRenderTheSameSceneForTheSameSeedAndAnotherForAnother) {
  for (const std::string name : {"train", "unseen"}) {
    SCOPED_TRACE(name);
    const cv::Mat a = ClutteredWorld(preset(name), 7).render().rgb;
    const cv::Mat again = ClutteredWorld(preset(name), 7).render().rgb;
    const cv::Mat other = ClutteredWorld(preset(name), 8).render().rgb;
    const cv::Mat plain = ClutteredWorld(ClutterConfig(), 7).render().rgb;
    EXPECT_EQ(cv::norm(a, again, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(a, other, cv::NORM_L1), 0.0);
    // The clutter shows: a good part of the image differs from the plain scene of the same trial.
    cv::Mat diff;
    cv::absdiff(a, plain, diff);
    cv::cvtColor(diff, diff, cv::COLOR_RGB2GRAY);
    EXPECT_GT(cv::countNonZero(diff > 30), a.total() / 50);
  }
  EXPECT_FALSE(clutter_preset("lab", nullptr));
}

TEST(Clutter, KeepsThePlainWorldsDepthPlanesTrialAfterTrial) {
  // Clutter laid out far out must not move the near plane past the bumper and the box (mj_setConst's extent).
  ClutteredWorld plain(ClutterConfig(), 1), cluttered(preset("unseen"), 1);
  for (uint64_t seed = 2; seed < 6; ++seed) {
    plain.world->reset(seed);
    cluttered.world->reset(seed);
    EXPECT_EQ(cluttered.world->mujoco_model()->stat.extent, plain.world->mujoco_model()->stat.extent) << seed;
    EXPECT_GT(cv::countNonZero(cluttered.render(/*mask=*/true).mask), 1000) << "seed " << seed << ": the box in view";
  }
}

TEST(Clutter, TheTwoPresetsDifferAndUnseenHasMore) {
  const ClutterConfig train = preset("train"), unseen = preset("unseen");
  EXPECT_NE(train.textures, unseen.textures);
  EXPECT_GT(unseen.boxes + unseen.lookalikes + unseen.cylinders + unseen.walls + unseen.occluders,
            train.boxes + train.lookalikes + train.cylinders + train.walls + train.occluders);
  EXPECT_FALSE(preset("none").enabled());
}

TEST(Clutter, ShadowsDarkenTheFloorButNotTheMask) {
  ClutterConfig shadows;
  shadows.shadows = true;
  const RenderedFrame shadowed = ClutteredWorld(shadows, 3).render(/*mask=*/true);
  const RenderedFrame plain = ClutteredWorld(ClutterConfig(), 3).render(/*mask=*/true);
  // Shadows leave the mask as it is (the segmentation pass is unlit, and draws no shadow map).
  for (uint64_t seed = 0; seed < 6; ++seed) {
    ClutterConfig no_shadows = preset("train");
    no_shadows.shadows = false;
    EXPECT_EQ(cv::norm(ClutteredWorld(preset("train"), seed).render(true).mask,
                       ClutteredWorld(no_shadows, seed).render(true).mask, cv::NORM_INF), 0.0) << "seed " << seed;
  }
  const cv::Mat with = shadowed.rgb, without = plain.rgb;
  cv::Mat grey_with, grey_without;
  cv::cvtColor(with, grey_with, cv::COLOR_RGB2GRAY);
  cv::cvtColor(without, grey_without, cv::COLOR_RGB2GRAY);
  cv::Mat darker = (grey_without - grey_with) > 20;
  EXPECT_GT(cv::countNonZero(darker), 500) << "the box should cast a shadow onto the floor in view";
}

TEST(Clutter, OccludersPassBetweenTheCameraAndTheBox) {
  ClutterConfig occluder;
  occluder.occluders = 1;
  ClutteredWorld plain(ClutterConfig(), 5), occluded(occluder, 5);
  // Over two periods of the occluder's pass (at most 9 s), the robot standing: the box's visible mask shrinks in
  // some frames and is whole in others.
  int hidden_frames = 0, whole_frames = 0;
  const int full = cv::countNonZero(plain.render(/*mask=*/true).mask);
  ASSERT_GT(full, 1000);
  for (int frame = 0; frame < 18 * 15; ++frame) {
    occluded.world->set_command(0, 0);
    occluded.world->advance_by(1.0 / 15);
    const int visible = cv::countNonZero(occluded.render(/*mask=*/true).mask);
    hidden_frames += visible < 0.97 * full;
    whole_frames += visible > 0.99 * full;
  }
  EXPECT_GT(hidden_frames, 3);
  EXPECT_GT(whole_frames, 100);
}

}  // namespace
}  // namespace pushflow::sim
