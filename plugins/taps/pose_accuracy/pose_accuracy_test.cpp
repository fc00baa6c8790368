#include "pose_accuracy_node.h"

#include <pose_metrics/bop_results.h>
#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace pushflow {
namespace {

using testing::FakeProcessContext;

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// One frame: the robot at (2, 0, 0), the camera at the robot (T_R_C = I), the box 1 m ahead along the optical axis;
// the estimate is the true T_C_O moved by `error_x_m`. The frame's RoI carries its camera; it is invalid (no mIoU)
// unless `roi` says where it lies.
void set_frame(FakeProcessContext& ctx, double error_x_m, int64_t stamp_ns, const msg::Roi* roi = nullptr) {
  const Eigen::Isometry3d T_W_R = translation(2, 0, 0);
  const Eigen::Isometry3d T_W_O = T_W_R * translation(0, 0, 1);
  ctx.set_stamp_ns(stamp_ns);
  ctx.set_input("estimate_camera", pose_to_msg(translation(error_x_m, 0, 1), stamp_ns, "C", "O"), stamp_ns);
  ctx.set_input("truth", pose_to_msg(T_W_O, stamp_ns, "W", "O"), stamp_ns);
  RoiFrame frame_roi;
  frame_roi.crop.camera =
      camera_info_to_msg(640, 360, 500, 500, 319.5, 179.5, Eigen::Isometry3d::Identity(), stamp_ns);
  EXPECT_TRUE(stamp_camera_pose(T_W_R, stamp_ns, &frame_roi.crop.camera).ok());
  if (roi) frame_roi.geometry = *roi;
  ctx.set_input("roi", frame_roi, stamp_ns);
}

TEST(PoseAccuracy, DeclaresTheWiringTheGraphsUse) {
  PoseAccuracy node;
  const NodeContract& c = node.contract();
  EXPECT_EQ(c.find_input("estimate_camera")->wiring.policy, InputPolicy::kExact);
  EXPECT_EQ(c.find_input("truth")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_TRUE(c.find_input("truth")->wiring.interpolate);
  EXPECT_TRUE(c.find_input("roi")->required);  // its camera places the truth in the camera frame
  EXPECT_EQ(c.find_input("roi")->type.name, "pushflow.RoiFrame");
  EXPECT_EQ(c.find_input("camera_info"), nullptr);
  EXPECT_EQ(c.find_input("robot_pose"), nullptr);
  EXPECT_EQ(c.find_input("im_id")->wiring.policy, InputPolicy::kLatestBefore);
}

TEST(PoseAccuracy, RecordsTheMeanAddOfTheEstimates) {
  PoseAccuracy node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  set_frame(ctx, 0.0, 100);
  ASSERT_TRUE(node.process(ctx).ok());
  set_frame(ctx, 0.03, 200);  // a pure translation error moves every model point by 30 mm
  ASSERT_TRUE(node.process(ctx).ok());
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("add_mm"), 15.0, 1e-6);
  EXPECT_EQ(ctx.metrics().at("estimates"), 2.0);
  EXPECT_EQ(ctx.metrics().count("roi_miou"), 0u);  // no valid RoI
}

TEST(PoseAccuracy, AValidRoiIsScoredAgainstTheTrueOne) {
  PoseAccuracy node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  // The box (0.49 x 0.33 x 0.365 m, its x along the optical axis z) 1 m ahead: the true RoI, padded 1.5 times its
  // larger projected side, centred on the principal point. A RoI of that geometry scores an IoU of 1.
  const Eigen::Isometry3d T_C_O = translation(0, 0, 1);
  double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = T_C_O * Eigen::Vector3d(k & 1 ? 0.245 : -0.245, k & 2 ? 0.165 : -0.165,
                                                      k & 4 ? 0.1825 : -0.1825);
    const double u = 500 * p.x() / p.z() + 319.5, v = 500 * p.y() / p.z() + 179.5;
    u_min = std::min(u_min, u), u_max = std::max(u_max, u), v_min = std::min(v_min, v), v_max = std::max(v_max, v);
  }
  const double side = 1.5 * std::max(u_max - u_min, v_max - v_min), size = 256, scale = side / size;
  msg::Roi roi;
  roi.set_valid(true);
  roi.set_size(256);
  roi.set_scale(scale);
  roi.set_x0(0.5 * (u_min + u_max) - side / 2 + scale / 2);
  roi.set_y0(0.5 * (v_min + v_max) - side / 2 + scale / 2);
  set_frame(ctx, 0.0, 100, &roi);
  ASSERT_TRUE(node.process(ctx).ok()) << ctx.log_text();
  // A second frame whose RoI lies beside the box (on another object): off target.
  roi.set_x0(roi.x0() + 2 * side);
  set_frame(ctx, 0.0, 200, &roi);
  ASSERT_TRUE(node.process(ctx).ok()) << ctx.log_text();
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("roi_miou"), 0.5, 1e-9);
  EXPECT_EQ(ctx.metrics().at("rois_valid"), 2);
  EXPECT_EQ(ctx.metrics().at("rois_off_target"), 1);
  EXPECT_NEAR(ctx.metrics().at("add_mm"), 0.0, 1e-9);  // the truth moved into the camera by the frame's T_W_C
}

TEST(PoseAccuracy, ARoiOfAnotherFrameIsAnErrorThatSaysSo) {
  PoseAccuracy node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  set_frame(ctx, 0.0, 100);
  ctx.set_stamp_ns(200);
  ctx.set_input("estimate_camera", pose_to_msg(translation(0, 0, 1), 200, "C", "O"), 200);
  const Status s = node.process(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("the latest RoI is from 100 ns"), std::string::npos) << s.message();
}

TEST(PoseAccuracy, WritesOneResultsRowPerEstimateWithTheIdsOfTheInputs) {
  const std::string path = ::testing::TempDir() + "/pose_accuracy_test_" + std::to_string(::getpid()) + ".csv";
  PoseAccuracy node;
  FakeProcessContext ctx(node);
  ctx.set_param("results_csv", path);
  ctx.set_param("obj_id", int64_t{5});
  ASSERT_TRUE(node.open(ctx).ok());
  set_frame(ctx, 0.0, 100);
  ASSERT_TRUE(node.process(ctx).ok());  // no id inputs: the scene_id parameter and a frame counter
  msg::Scalar id;
  id.set_value(3);
  ctx.set_input("scene_id", id, 150);
  id.set_value(42);
  ctx.set_input("im_id", id, 150);
  set_frame(ctx, 0.01, 200);
  ASSERT_TRUE(node.process(ctx).ok());
  id.set_value(2.5);
  ctx.set_input("im_id", id, 250);
  set_frame(ctx, 0.0, 300);
  EXPECT_FALSE(node.process(ctx).ok());  // not a BOP id
  ASSERT_TRUE(node.close(ctx).ok());

  std::vector<pose_metrics::BopResult> rows;
  ASSERT_TRUE(pose_metrics::read_bop_results_file(path, &rows).ok());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].scene_id, 1);
  EXPECT_EQ(rows[0].im_id, 0);
  EXPECT_EQ(rows[1].scene_id, 3);
  EXPECT_EQ(rows[1].im_id, 42);
  EXPECT_EQ(rows[1].obj_id, 5);
  EXPECT_NEAR(rows[1].t_mm.x(), 10.0, 1e-9);
  EXPECT_NEAR(rows[1].t_mm.z(), 1000.0, 1e-9);
  std::remove(path.c_str());
}

TEST(PoseAccuracy, OpenNamesTheParameterOfAMissingModel) {
  PoseAccuracy node;
  FakeProcessContext ctx(node);
  ctx.set_param("model", std::string("/nonexistent/model.ply"));
  const Status s = node.open(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'model'"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow
