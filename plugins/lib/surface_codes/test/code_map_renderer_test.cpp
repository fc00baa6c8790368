#include "surface_codes/code_map_renderer.h"

#include "surface_codes/code_builder.h"
#include "surface_codes/code_map.h"
#include "surface_codes/surface_sampling.h"

#include "object_model/testing_meshes.h"

#include <gtest/gtest.h>

namespace pushflow::surface_codes {
namespace {

class CodeMapRendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto points = sample_surface_points(box_, 4096, 1);
    book_ = CodeBook::from_assignment(10, points, assign_surface_codes(points, {10, 20}), 1);
    // The box 1.2 m in front of the camera, turned so that three faces show.
    T_C_O_ = Eigen::Translation3d(0.05, 0.02, 1.2) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX());
    camera_ = {260.8335, 260.8335, 320.0, 180.0, 640, 360};
  }
  TriangleMesh box_ = object_model::testing::make_box_mesh(0.49, 0.33, 0.365);
  CodeBook book_;
  Eigen::Isometry3d T_C_O_;
  PinholeCamera camera_;
  // Covers the box: its projection spans roughly x 220..420, y 80..280.
  RoiGeometry roi_ = RoiGeometry::from_square(170.0, 30.0, 300.0, 64);
};

TEST_F(CodeMapRendererTest, HitsLieOnTheSurfaceUnderTheirCellCentres) {
  const CodeMapRenderer renderer(box_, book_);
  const RenderedCodeMap rendered = renderer.render(T_C_O_, camera_, roi_, 32);
  int hits = 0;
  for (int row = 0; row < 32; ++row) {
    for (int col = 0; col < 32; ++col) {
      const int class_id = rendered.class_map.at<int>(row, col);
      const cv::Vec3f p = rendered.surface_points_m.at<cv::Vec3f>(row, col);
      if (class_id == kNoClass) {
        EXPECT_TRUE(std::isnan(p[0]));
        continue;
      }
      ++hits;
      const Eigen::Vector3d p_O(p[0], p[1], p[2]);
      const Eigen::Vector2d uv = camera_.project(T_C_O_ * p_O);
      EXPECT_LT((uv - roi_.map_cell_centre_in_image(col, row, 32)).norm(), 1e-3) << row << "," << col;
      // On the surface: one coordinate at its half extent.
      const Eigen::Vector3d on_face = p_O.cwiseAbs().cwiseQuotient(Eigen::Vector3d(0.245, 0.165, 0.1825));
      EXPECT_NEAR(on_face.maxCoeff(), 1.0, 1e-5);
      // The face seen is the one turned towards the camera (the first hit, not the back face).
      Eigen::Index axis = 0;
      on_face.maxCoeff(&axis);
      Eigen::Vector3d normal_O = Eigen::Vector3d::Zero();
      normal_O[axis] = p_O[axis] > 0 ? 1 : -1;
      const Eigen::Vector3d camera_O = T_C_O_.inverse().translation();
      EXPECT_GT(normal_O.dot(camera_O - p_O), 0) << row << "," << col;
      // The class is that of the nearest code book point.
      float best = 1e30f;
      for (uint32_t c = 0; c < book_.num_classes(); ++c) {
        best = std::min(best, (book_.point_m(c) - p_O.cast<float>()).squaredNorm());
      }
      EXPECT_FLOAT_EQ((book_.point_m(class_id) - p_O.cast<float>()).squaredNorm(), best);
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 32 * 32 - 50);  // the RoI's corners show no box
  EXPECT_EQ(rendered.class_map.at<int>(0, 0), kNoClass);
}

TEST_F(CodeMapRendererTest, BoxBehindTheCameraIsNotSeen) {
  const CodeMapRenderer renderer(box_, book_);
  const Eigen::Isometry3d behind = Eigen::Translation3d(0, 0, -1.5) * Eigen::Isometry3d::Identity();
  const RenderedCodeMap rendered = renderer.render(behind, camera_, roi_, 16);
  EXPECT_EQ(cv::countNonZero(rendered.class_map != kNoClass), 0);
}

}  // namespace
}  // namespace pushflow::surface_codes
