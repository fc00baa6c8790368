// The RoI maths: projecting a box (thesis eqs. 4-7), squaring and padding it, and the bilinear crop.
#include "roi/roi_crop.h"
#include "roi/roi_projection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::roi {
namespace {

using camera::PinholeCamera;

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

}  // namespace
}  // namespace pushflow::roi
