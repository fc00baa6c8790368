// The region tracker on frames MuJoCo rendered of the box on the floor in front of the robot: seeded with the true
// pose it stays there; seeded 2 cm and 5 degrees off it converges back within the default schedule (4 scales, 2
// steps each); a seed off the box gives a low confidence; bad frames and seeds are refused with the reason.

#include "region_tracking/region_tracker.h"

#include "rendered_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

namespace pushflow::region_tracking {
namespace {

std::shared_ptr<const ContourModel> box_model() {
  static const std::shared_ptr<const ContourModel> model = [] {
    object_model::TriangleMesh mesh;
    EXPECT_TRUE(object_model::read_object_model("obj_000001.ply", 0.001, "model", &mesh).ok());
    auto m = std::make_shared<ContourModel>();
    EXPECT_TRUE(ContourModel::build(mesh, ContourModelOptions{}, "test", m.get()).ok());
    return m;
  }();
  return model;
}

struct Error {
  double translation_m, rotation_rad;
};
Error pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return {(a.translation() - b.translation()).norm(), Eigen::AngleAxisd(d.linear()).angle()};
}

// The box on the floor in front of the robot, x_R ahead, y_R to the left, turned by yaw.
Eigen::Isometry3d box_on_floor(const testing::RenderedScene& scene, double x, double y, double yaw) {
  Eigen::Isometry3d T_R_O = Eigen::Isometry3d::Identity();
  T_R_O.translation() = Eigen::Vector3d(x, y, scene.box_centre_height_m);
  T_R_O.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return scene.T_W_C.inverse() * scene.world->T_W_R() * T_R_O;
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T_C_O, double translation_m, double rotation_rad,
                            std::mt19937* rng) {
  std::normal_distribution<double> n;
  const Eigen::Vector3d t = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized() * translation_m;
  const Eigen::Vector3d axis = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized();
  Eigen::Isometry3d T = T_C_O;
  // Turned about the box's own centre, moved in the camera frame.
  T.linear() = T_C_O.linear() * Eigen::AngleAxisd(rotation_rad, axis).toRotationMatrix();
  T.translation() += t;
  return T;
}

class RegionTrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new testing::RenderedScene(); }
  static void TearDownTestSuite() { delete scene_; }
  static testing::RenderedScene* scene_;
};
testing::RenderedScene* RegionTrackerTest::scene_ = nullptr;

// Eight seeds 2 cm and 5 degrees off the truth in each of three frames, each tracked by a tracker that learnt its
// colours at the truth. Most land within a few millimetres; a few stop at a pose whose silhouette is all but the
// true one's (the box 1-1.5 cm farther along the line of sight and turned by 3 degrees: contours alone hardly
// tell depth), which bounds the worst case.
TEST_F(RegionTrackerTest, ConvergesFromTwoCentimetresAndFiveDegrees) {
  std::mt19937 rng(5);
  std::vector<double> translation, rotation;
  for (const auto& [x, y, yaw] : {std::tuple{0.9, 0.0, 0.0}, std::tuple{1.1, 0.15, 0.4}, std::tuple{1.4, -0.2, -0.6}}) {
    const Eigen::Isometry3d truth = box_on_floor(*scene_, x, y, yaw);
    const sim::RenderedFrame frame = scene_->render(truth, /*rgb=*/true, /*mask=*/false);
    for (int i = 0; i < 8; ++i) {
      RegionTracker tracker(box_model(), RegionTrackerOptions{});
      TrackResult result;
      ASSERT_TRUE(tracker.track(frame.rgb, scene_->camera, truth, &result).ok());
      const Error stay = pose_error(truth, result.T_C_O);
      EXPECT_LT(stay.translation_m, 0.004) << "seeded with the truth at x " << x;
      EXPECT_LT(stay.rotation_rad, 0.5 * M_PI / 180) << "seeded with the truth at x " << x;
      EXPECT_GT(result.confidence, 0.7);
      const Eigen::Isometry3d seed = perturbed(truth, 0.02, 5.0 * M_PI / 180, &rng);
      ASSERT_TRUE(tracker.track(frame.rgb, scene_->camera, seed, &result).ok());
      const Error e = pose_error(truth, result.T_C_O);
      translation.push_back(e.translation_m);
      rotation.push_back(e.rotation_rad);
      EXPECT_LT(e.translation_m, 0.02) << "x " << x << " seed " << i;
      EXPECT_LT(e.rotation_rad, 4.0 * M_PI / 180) << "x " << x << " seed " << i;
    }
  }
  ASSERT_EQ(translation.size(), 24u);
  std::sort(translation.begin(), translation.end());
  std::sort(rotation.begin(), rotation.end());
  EXPECT_LT(translation[12], 0.003) << "median";
  EXPECT_LT(rotation[12], 0.5 * M_PI / 180) << "median";
  std::printf("from 2 cm / 5 deg: median %.1f mm %.2f deg, worst %.1f mm %.2f deg\n", translation[12] * 1000,
              rotation[12] * 180 / M_PI, translation.back() * 1000, rotation.back() * 180 / M_PI);
}

TEST_F(RegionTrackerTest, ASeedOffTheBoxHasALowConfidence) {
  const Eigen::Isometry3d truth = box_on_floor(*scene_, 1.0, 0.0, 0.2);
  const sim::RenderedFrame frame = scene_->render(truth, true, false);
  RegionTracker tracker(box_model(), RegionTrackerOptions{});
  TrackResult on, off;
  ASSERT_TRUE(tracker.track(frame.rgb, scene_->camera, truth, &on).ok());
  // 0.35 m to the side, on the bare floor: out of the lines' reach.
  ASSERT_TRUE(tracker.track(frame.rgb, scene_->camera, box_on_floor(*scene_, 1.0, 0.35, 0.2), &off).ok());
  EXPECT_GT(on.confidence, 0.7);
  EXPECT_LT(off.confidence, 0.3);
}

TEST_F(RegionTrackerTest, RefusesBadFramesAndSeeds) {
  const Eigen::Isometry3d truth = box_on_floor(*scene_, 1.0, 0.0, 0.0);
  const sim::RenderedFrame frame = scene_->render(truth, true, false);
  RegionTracker tracker(box_model(), RegionTrackerOptions{});
  TrackResult result;
  EXPECT_NE(tracker.track(cv::Mat(), scene_->camera, truth, &result).message().find("empty"), std::string::npos);
  cv::Mat small;
  cv::resize(frame.rgb, small, cv::Size(320, 180));
  EXPECT_NE(tracker.track(small, scene_->camera, truth, &result).message().find("320x180"), std::string::npos);
  Eigen::Isometry3d behind = truth;
  behind.translation().z() = -1.0;
  EXPECT_NE(tracker.track(frame.rgb, scene_->camera, behind, &result).message().find("behind the camera"),
            std::string::npos);
  Eigen::Isometry3d aside = truth;
  aside.translation().x() += 5.0;  // far outside the image
  EXPECT_NE(tracker.track(frame.rgb, scene_->camera, aside, &result).message().find("off the image"),
            std::string::npos);
  EXPECT_FALSE(tracker.initialized());
}

}  // namespace
}  // namespace pushflow::region_tracking
