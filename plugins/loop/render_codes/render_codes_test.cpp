#include "code_noise.h"
#include "render_codes_node.h"

#include "object_model/triangle_mesh.h"

#include <pushflow/assets.h>
#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <optional>

namespace pushflow::render_codes {
namespace {

using testing::FakeProcessContext;

// ---------------------------------------------------------------------------------------------------------------
// Noise helpers.

TEST(CodeNoise, RampRunsFromTheFirstToTheLastBit) {
  const auto p = flip_probability_ramp(5, 0.0, 0.4);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_DOUBLE_EQ(p[0], 0.0);
  EXPECT_DOUBLE_EQ(p[2], 0.2);
  EXPECT_DOUBLE_EQ(p[4], 0.4);
}

TEST(CodeNoise, FlipsOnlyInsideTheMaskAtTheGivenRates) {
  std::vector<cv::Mat> channels(4);
  channels[0] = cv::Mat::zeros(100, 100, CV_32FC1);
  channels[0](cv::Rect(0, 0, 100, 50)).setTo(1.0f);  // top half is object
  for (int c = 1; c < 4; ++c) channels[c] = cv::Mat::zeros(100, 100, CV_32FC1);
  std::mt19937_64 rng(1);
  flip_code_bits({0.0, 1.0, 0.25}, &rng, &channels);
  EXPECT_EQ(cv::countNonZero(channels[1]), 0);
  EXPECT_EQ(cv::countNonZero(channels[2]), 5000);                     // every object cell, none of the rest
  EXPECT_EQ(cv::countNonZero(channels[2](cv::Rect(0, 50, 100, 50))), 0);
  EXPECT_NEAR(cv::countNonZero(channels[3]), 1250, 4 * std::sqrt(5000 * 0.25 * 0.75));
}

TEST(CodeNoise, ErosionShrinksTheMaskByItsRadius) {
  cv::Mat mask = cv::Mat::zeros(20, 20, CV_32FC1);
  mask(cv::Rect(5, 5, 10, 10)).setTo(1.0f);
  erode_mask(0, &mask);
  EXPECT_EQ(cv::countNonZero(mask), 100);
  erode_mask(2, &mask);
  EXPECT_EQ(cv::countNonZero(mask), 36);  // 10 - 2 * 2 = 6 cells a side
}

// ---------------------------------------------------------------------------------------------------------------
// The node, driven through the SDK's test double of the executor's context.

// The shipped box: its half extents, read from the model the node uses.
Eigen::Vector3d shipped_half_extent_m() {
  object_model::TriangleMesh mesh;
  const pushflow::Status status = object_model::read_ply_mesh(pushflow::asset_path("obj_000001.ply"), 0.001, &mesh);
  EXPECT_TRUE(status.ok()) << status.message();
  return status.ok() ? Eigen::Vector3d(0.5 * (mesh.max_corner_m() - mesh.min_corner_m())) : Eigen::Vector3d::Zero();
}

// First intersection of a ray with a centred box (slab method), written independently of the renderer.
std::optional<Eigen::Vector3d> ray_box_hit(const Eigen::Vector3d& half_extent_m, const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction) {
  double t_near = -1e30, t_far = 1e30;
  for (int a = 0; a < 3; ++a) {
    double t0 = (-half_extent_m[a] - origin[a]) / direction[a], t1 = (half_extent_m[a] - origin[a]) / direction[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_near <= 0) return std::nullopt;
  return origin + t_near * direction;
}

// The node runs on its defaults: the shipped model and the shipped code book, shared assets (plugins/assets) found
// by pushflow::resolve_path (tests run from the build tree).
class RenderCodesNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_.set_stamp_ns(kStamp);
    T_R_C_.setIdentity();
    T_R_C_.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // looking along the robot's x
    T_R_C_.translation() << 0.3, 0.0, 0.5;
    T_W_R_ = Eigen::Translation3d(2.0, -1.0, 0.0) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ());
    T_C_O_ = Eigen::Translation3d(0.05, 0.12, 1.25) * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(-1.3, Eigen::Vector3d::UnitX());
    camera_.set_width(640);
    camera_.set_height(360);
    camera_.set_fx(260.8335);
    camera_.set_fy(260.8335);
    camera_.set_cx(320.0);
    camera_.set_cy(180.0);
    *camera_.mutable_t_r_c() = pose_to_msg(T_R_C_, 0, "R", "C");
    ASSERT_TRUE(stamp_camera_pose(T_W_R_, kStamp, &camera_).ok());
    // A 256-pixel RoI over the 240-pixel image square around the box.
    roi_.set_x0(200.0 + 0.5 * 240.0 / 256.0);
    roi_.set_y0(60.0 + 0.5 * 240.0 / 256.0);
    roi_.set_scale(240.0 / 256.0);
    roi_.set_size(256);
    roi_.set_valid(true);
  }

  // The RoI (its crop is not read) with the frame's camera, and the true object pose.
  void set_inputs(FakeProcessContext* ctx) const {
    ImageFrame frame;
    frame.camera = camera_;
    ctx->set_input("roi", RoiFrame{roi_, frame}, kStamp);
    ctx->set_input("object_pose", pose_to_msg(T_W_R_ * T_R_C_ * T_C_O_, 0, "W", "O"), kStamp);
  }

  const msg::Correspondences* fire() {
    set_inputs(&ctx_);
    const Status status = node_.process(ctx_);
    EXPECT_TRUE(status.ok()) << status.message();
    return ctx_.last_output<msg::Correspondences>("correspondences");
  }

  Eigen::Vector2d project(const Eigen::Vector3d& p_O) const {
    const Eigen::Vector3d p_C = T_C_O_ * p_O;
    return {260.8335 * p_C.x() / p_C.z() + 320.0, 260.8335 * p_C.y() / p_C.z() + 180.0};
  }

  static constexpr int64_t kStamp = 3'000'000'000;
  RenderCodesNode node_;
  FakeProcessContext ctx_{node_, "codes"};
  Eigen::Isometry3d T_R_C_, T_W_R_, T_C_O_;
  msg::CameraInfo camera_;
  msg::Roi roi_;
};

TEST_F(RenderCodesNodeTest, NoiseFreeCodesDecodeOntoTheTrueSurfaceAndReprojectOntoTheirPixels) {
  ASSERT_TRUE(node_.open(ctx_).ok()) << ctx_.log_text();
  const msg::Correspondences* out = fire();
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->header().stamp_ns(), kStamp);
  EXPECT_EQ(out->camera().t_w_c().position().x(), camera_.t_w_c().position().x());  // the pairs carry the camera
  ASSERT_GT(out->pair_size(), 2000);  // the box fills a good part of the 128 x 128 map

  const Eigen::Isometry3d T_O_C = T_C_O_.inverse();
  const Eigen::Vector3d half_extent_m = shipped_half_extent_m();
  ASSERT_GT(half_extent_m.minCoeff(), 0.05);
  double sum_error_px = 0, max_error_px = 0, max_surface_error_m = 0;
  for (const auto& pair : out->pair()) {
    // Pixels are code map cell centres: (u - x0) / scale = 2 j + 0.5.
    const double j = ((pair.u() - roi_.x0()) / roi_.scale() - 0.5) / 2.0;
    ASSERT_NEAR(j, std::round(j), 1e-9);
    // The true surface point under the pixel, found independently.
    const Eigen::Vector3d ray_C((pair.u() - 320.0) / 260.8335, (pair.v() - 180.0) / 260.8335, 1.0);
    const auto hit = ray_box_hit(half_extent_m, T_O_C.translation(), T_O_C.linear() * ray_C);
    ASSERT_TRUE(hit.has_value()) << "a pair off the object at " << pair.u() << ", " << pair.v();
    const Eigen::Vector3d decoded(pair.x(), pair.y(), pair.z());
    max_surface_error_m = std::max(max_surface_error_m, (decoded - *hit).norm());
    const double error_px = (project(decoded) - Eigen::Vector2d(pair.u(), pair.v())).norm();
    sum_error_px += error_px;
    max_error_px = std::max(max_error_px, error_px);
  }
  // Leaf classes of the 16-level codes are ~14 mm^2 patches: their points lie within a few mm of any point in them.
  EXPECT_LT(max_surface_error_m, 0.006);
  EXPECT_LT(sum_error_px / out->pair_size(), 0.5);
  EXPECT_LT(max_error_px, 1.5);
}

TEST_F(RenderCodesNodeTest, FineBitNoiseAndErosionDegradeButKeepTheCoarseGeometry) {
  ctx_.set_param("bit_flip_prob_first", 0.0);
  ctx_.set_param("bit_flip_prob_last", 0.5);
  ctx_.set_param("mask_erosion_cells", int64_t{3});
  ASSERT_TRUE(node_.open(ctx_).ok());
  const msg::Correspondences* noisy = fire();
  ASSERT_NE(noisy, nullptr);
  const int noisy_pairs = noisy->pair_size();
  double sum_error_px = 0;
  for (const auto& pair : noisy->pair()) {
    sum_error_px += (project({pair.x(), pair.y(), pair.z()}) - Eigen::Vector2d(pair.u(), pair.v())).norm();
  }
  const double mean_noisy_px = sum_error_px / noisy_pairs;

  RenderCodesNode clean_node;
  FakeProcessContext clean_ctx(clean_node, "codes");
  ASSERT_TRUE(clean_node.open(clean_ctx).ok());
  set_inputs(&clean_ctx);
  ASSERT_TRUE(clean_node.process(clean_ctx).ok());
  const int clean_pairs = clean_ctx.last_output<msg::Correspondences>("correspondences")->pair_size();

  EXPECT_LT(noisy_pairs, clean_pairs - 200);  // three cells eroded all round the silhouette
  EXPECT_GT(mean_noisy_px, 1.0);              // fine bits are now random
  EXPECT_LT(mean_noisy_px, 40.0);             // but the coarse bits keep points well inside the ~200 px box
}

TEST_F(RenderCodesNodeTest, InvalidRoiGivesEmptyCorrespondences) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  roi_.set_valid(false);
  roi_.set_status("predicted object is behind the camera");
  const msg::Correspondences* out = fire();
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->pair_size(), 0);
  EXPECT_NE(ctx_.log_text().find("behind the camera"), std::string::npos);
}

TEST_F(RenderCodesNodeTest, AFrameWithoutACameraPoseIsAnErrorThatSaysSo) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  camera_.clear_t_w_c();
  set_inputs(&ctx_);
  const Status status = node_.process(ctx_);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no camera pose T_W_C"), std::string::npos) << status.message();
  ASSERT_NE(ctx_.last_output<msg::Correspondences>("correspondences"), nullptr);  // the RoI is still answered
}

TEST_F(RenderCodesNodeTest, RoiSizeMustFitTheStride) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  roi_.set_size(255);
  set_inputs(&ctx_);
  const Status status = node_.process(ctx_);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("output_stride"), std::string::npos);
}

TEST_F(RenderCodesNodeTest, OpenNamesAMissingCodeFile) {
  ctx_.set_param("codes", std::string("no/such/codes.pfcodes"));
  const Status status = node_.open(ctx_);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no/such/codes.pfcodes"), std::string::npos);
}

}  // namespace
}  // namespace pushflow::render_codes
