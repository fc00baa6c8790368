#include "pose_to_bbox_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <fstream>

#include <unistd.h>

namespace pushflow::pose_to_bbox {
namespace {

using camera::PinholeCamera;
using roi::RoiGeometry;
using testing::FakeProcessContext;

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
    ASSERT_TRUE(stamp_camera_pose(T_W_R_, kStamp, &info).ok());
  }
  void TearDown() override { expect_outputs_carry_the_frame_stamp(); }

  // Every packet emitted since the last fire() (or in the whole test) carries the frame's timestamp.
  void expect_outputs_carry_the_frame_stamp() const {
    std::vector<int64_t> stamps;
    for (const auto& out : ctx_.outputs<RoiFrame>("roi")) {
      stamps.push_back(out.first);
      stamps.push_back(out.second->geometry.header().stamp_ns());
    }
    for (const auto& out : ctx_.outputs<msg::Pose>("prediction_camera")) stamps.push_back(out.first);
    for (int64_t stamp : stamps) EXPECT_EQ(stamp, ctx_.stamp_ns()) << "outputs carry the frame's timestamp";
  }

  // Fires the node with the object at T_C_O (the test's ground truth, turned into the world prediction).
  Status fire(const Eigen::Isometry3d& T_C_O) {
    expect_outputs_carry_the_frame_stamp();
    ctx_.clear_outputs();
    ctx_.set_input("image", frame_, kStamp);
    ctx_.set_input("prediction", pose_to_msg(T_W_R_ * T_R_C_ * T_C_O, 0, "W", "O"), kStamp - 5'000'000);
    return node_.process(ctx_);
  }

  // The last RoI's geometry, and its crop (null when it has none).
  const msg::Roi* last_roi() const {
    const RoiFrame* r = ctx_.last_output<RoiFrame>("roi");
    return r ? &r->geometry : nullptr;
  }
  const ImageFrame* last_crop() const {
    const RoiFrame* r = ctx_.last_output<RoiFrame>("roi");
    return r && !r->crop.pixels.empty() ? &r->crop : nullptr;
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
  EXPECT_EQ(c.find_input("detection")->type.name, "pushflow.RoiFrame");
  EXPECT_EQ(c.find_input("detection")->wiring.policy, InputPolicy::kExact);
  for (const char* optional : {"prediction", "detection"})
    EXPECT_FALSE(c.find_input(optional)->required) << optional;
  ASSERT_EQ(c.outputs.size(), 2u);
  EXPECT_EQ(c.find_output("roi")->type.name, "pushflow.RoiFrame");
  EXPECT_EQ(c.find_output("prediction_camera")->type.name, "pushflow.msg.Pose");
  EXPECT_EQ(std::get<double>(c.find_param("pad_ratio")->default_value), 1.5);
  EXPECT_EQ(std::get<int64_t>(c.find_param("size")->default_value), 256);
  EXPECT_EQ(c.find_input("prediction")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_FALSE(c.find_input("prediction")->wiring.interpolate);
  EXPECT_FALSE(c.is_source);
}

TEST_F(PoseToBboxNodeTest, RoiMatchesAnIndependentProjectionThroughTheFrameChain) {
  ASSERT_TRUE(node_.open(ctx_).ok()) << ctx_.log_text();
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.1, 0.15, 1.3) *
                                  Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(fire(T_C_O).ok()) << ctx_.log_text();

  const msg::Roi* roi = last_roi();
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

  const ImageFrame* image = last_crop();
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->pixels.size(), cv::Size(256, 256));
  EXPECT_EQ(image->pixels.type(), CV_8UC3);
  EXPECT_EQ(image->pixels.at<cv::Vec3b>(128, 128), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(image->camera.fx(), 260.8335);  // the full image's camera, its pose included
  EXPECT_EQ(image->camera.t_w_c().position().x(), frame_.camera.t_w_c().position().x());
}

// A prediction made for 0.4 s before the frame, the robot 0.2 m further along since: carried, the box is where it
// was on the bumper; as it is, the box is 0.2 m nearer to the camera.
TEST_F(PoseToBboxNodeTest, CarryPredictionMovesAnOlderPredictionWithTheRobot) {
  const Eigen::Isometry3d T_C_O(Eigen::Translation3d(0.0, 0.1, 1.2));
  const Eigen::Isometry3d T_W_R_then = T_W_R_;
  const int64_t then = kStamp - 400'000'000;
  const msg::Pose prediction = pose_to_msg(T_W_R_then * T_R_C_ * T_C_O, then, "W", "O");
  for (const bool carry : {true, false}) {
    SCOPED_TRACE(carry ? "carried" : "as it is");
    PoseToBboxNode node;
    FakeProcessContext ctx{node, "roi"};
    ctx.set_param("model", std::string(model_path_));
    ctx.set_param("carry_prediction", carry);
    ASSERT_TRUE(node.open(ctx).ok()) << ctx.log_text();
    ImageFrame frame = frame_;
    ASSERT_TRUE(stamp_camera_pose(T_W_R_then, then, &frame.camera).ok());
    ctx.set_stamp_ns(then);
    ctx.set_input("image", frame, then);
    ctx.set_input("prediction", prediction, then);
    ASSERT_TRUE(node.process(ctx).ok());
    ASSERT_TRUE(stamp_camera_pose(T_W_R_then * Eigen::Translation3d(0.2, 0.0, 0.0), kStamp, &frame.camera).ok());
    ctx.set_stamp_ns(kStamp);
    ctx.set_input("image", frame, kStamp);
    ASSERT_TRUE(node.process(ctx).ok());
    const msg::Pose* predicted = ctx.last_output<msg::Pose>("prediction_camera");
    ASSERT_NE(predicted, nullptr);
    EXPECT_NEAR(predicted->position().y(), 0.1, 1e-9);
    EXPECT_NEAR(predicted->position().z(), carry ? 1.2 : 1.0, 1e-9);
  }
}

TEST_F(PoseToBboxNodeTest, PadRatioAndSizeParametersApply) {
  ctx_.set_param("pad_ratio", 2.0);
  ctx_.set_param("size", int64_t{128});
  ASSERT_TRUE(node_.open(ctx_).ok());
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.0, 0.1, 1.0) * Eigen::Isometry3d::Identity();
  ASSERT_TRUE(fire(T_C_O).ok());
  const msg::Roi* roi = last_roi();
  const RoiGeometry expected = expected_roi(T_C_O, 2.0, 128);
  EXPECT_NEAR(roi->scale(), expected.scale, 1e-9);
  EXPECT_EQ(last_crop()->pixels.cols, 128);
}

TEST_F(PoseToBboxNodeTest, PartlyOutsideTheImageIsPaddedWithThePadValue) {
  ctx_.set_param("pad_value", 77.0);
  ASSERT_TRUE(node_.open(ctx_).ok());
  // Centre 0.9 m left of the optical axis at 1.2 m: u ~ 125 px, RoI reaches past the left edge.
  ASSERT_TRUE(fire(Eigen::Translation3d(-0.9, 0.0, 1.2) * Eigen::Isometry3d::Identity()).ok());
  const msg::Roi* roi = last_roi();
  ASSERT_TRUE(roi->valid());
  EXPECT_LT(roi->x0(), -0.5);
  const ImageFrame* image = last_crop();
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->pixels.at<cv::Vec3b>(128, 0), cv::Vec3b(77, 77, 77));
  EXPECT_EQ(image->pixels.at<cv::Vec3b>(128, 255), cv::Vec3b(10, 20, 30));
}

TEST_F(PoseToBboxNodeTest, BehindTheCameraGivesAnInvalidRoiAndNoImage) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  ASSERT_TRUE(fire(Eigen::Translation3d(0.0, 0.0, -2.0) * Eigen::Isometry3d::Identity()).ok());
  const msg::Roi* roi = last_roi();
  ASSERT_NE(roi, nullptr);
  EXPECT_FALSE(roi->valid());
  EXPECT_NE(roi->status().find("behind the camera"), std::string::npos);
  EXPECT_EQ(last_crop(), nullptr);
  EXPECT_NE(ctx_.last_output<msg::Pose>("prediction_camera"), nullptr);  // the transform is still meaningful
  EXPECT_NE(ctx_.log_text().find("behind the camera"), std::string::npos);
}

TEST_F(PoseToBboxNodeTest, PartlyBehindTheCameraIsCutAtTheNearPlane) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  // The box centre 0.1 m in front of the camera: its far half is in front of the 0.05 m near plane.
  ASSERT_TRUE(fire(Eigen::Translation3d(0.0, 0.0, 0.1) * Eigen::Isometry3d::Identity()).ok());
  const msg::Roi* roi = last_roi();
  ASSERT_TRUE(roi->valid());
  EXPECT_NE(roi->status().find("near plane"), std::string::npos);
  EXPECT_NE(last_crop(), nullptr);
}

TEST_F(PoseToBboxNodeTest, WhollyOutsideTheImageGivesAnInvalidRoiAndCountsIt) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(fire(Eigen::Translation3d(5.0, 0.0, 1.5) * Eigen::Isometry3d::Identity()).ok());
    const msg::Roi* roi = last_roi();
    ASSERT_NE(roi, nullptr);
    EXPECT_FALSE(roi->valid());
    EXPECT_NE(roi->status().find("outside the image"), std::string::npos);
    EXPECT_EQ(last_crop(), nullptr);
  }
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_NE(ctx_.log_text().find("5 frames, 0 RoIs"), std::string::npos) << ctx_.log_text();
  EXPECT_NE(ctx_.log_text().find("5 outside the image"), std::string::npos) << ctx_.log_text();
}

TEST_F(PoseToBboxNodeTest, MissingInputsGiveAnInvalidRoiWithTheFramesCamera) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  ImageFrame without_pose = frame_;
  without_pose.camera.clear_t_w_c();
  ctx_.set_input("image", without_pose, kStamp);
  ctx_.set_input("prediction", pose_to_msg(T_W_R_, 0, "W", "O"), kStamp);
  ASSERT_TRUE(node_.process(ctx_).ok());
  EXPECT_FALSE(last_roi()->valid());
  EXPECT_NE(last_roi()->status().find("no camera pose T_W_C"), std::string::npos) << last_roi()->status();
  EXPECT_NE(last_roi()->status().find("camera_pose"), std::string::npos) << "names the plugin that stamps it";
  EXPECT_EQ(ctx_.last_output<RoiFrame>("roi")->crop.camera.fx(), 260.8335);  // an invalid RoI keeps the camera
  ctx_.set_input("image", frame_, kStamp);
  ctx_.clear_input("prediction");
  ASSERT_TRUE(node_.process(ctx_).ok());
  EXPECT_NE(last_roi()->status().find("no prediction"), std::string::npos);
}

// A valid detection of the frame is the frame's RoI, as it is, with no prediction_camera; an invalid one (the
// detector did not run) leaves the prediction's RoI.
TEST_F(PoseToBboxNodeTest, AValidDetectionIsTheFramesRoiAndAnInvalidOneLeavesThePrediction) {
  ASSERT_TRUE(node_.open(ctx_).ok()) << ctx_.log_text();
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.0, 0.1, 1.5) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY());
  RoiFrame detection;
  detection.geometry.set_valid(true);
  detection.geometry.set_x0(11.0);
  detection.geometry.set_scale(0.5);
  detection.geometry.set_size(256);
  detection.geometry.set_status("ok, score 0.90");
  detection.geometry.mutable_header()->set_stamp_ns(kStamp);  // a detector stamps its RoI with the frame time
  ctx_.set_input("detection", detection, kStamp);
  ASSERT_TRUE(fire(T_C_O).ok());
  ASSERT_NE(last_roi(), nullptr);
  EXPECT_EQ(last_roi()->status(), "ok, score 0.90");
  EXPECT_DOUBLE_EQ(last_roi()->x0(), 11.0);
  EXPECT_TRUE(ctx_.outputs<msg::Pose>("prediction_camera").empty());

  detection.geometry.set_valid(false);
  detection.geometry.set_status("not run: the track is tracking");
  ctx_.set_input("detection", detection, kStamp);
  ASSERT_TRUE(fire(T_C_O).ok());
  const RoiGeometry expected = expected_roi(T_C_O, 1.5, 256);
  EXPECT_NEAR(last_roi()->x0(), expected.x0, 1e-6);
  EXPECT_EQ(ctx_.outputs<msg::Pose>("prediction_camera").size(), 1u);
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_DOUBLE_EQ(ctx_.metrics().at("rois_from_detection"), 1.0);
}

TEST_F(PoseToBboxNodeTest, MalformedDataIsAnErrorStatusNotACrash) {
  ASSERT_TRUE(node_.open(ctx_).ok());
  frame_.camera.mutable_t_w_c()->mutable_orientation()->set_w(0.0);
  frame_.camera.mutable_t_w_c()->mutable_orientation()->set_x(0.0);
  frame_.camera.mutable_t_w_c()->mutable_orientation()->set_y(0.0);
  frame_.camera.mutable_t_w_c()->mutable_orientation()->set_z(0.0);
  const Status status = fire(Eigen::Translation3d(0.0, 0.0, 1.5) * Eigen::Isometry3d::Identity());
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("T_W_C"), std::string::npos) << status.message();
  EXPECT_FALSE(last_roi()->valid());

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
