#include "camera_pose_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

namespace pushflow::camera_pose {
namespace {

using testing::FakeProcessContext;

constexpr int64_t kStamp = 1'500'000'000;

Eigen::Isometry3d pose(double x, double y, double yaw) {
  return Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

class CameraPoseTest : public ::testing::Test {
 protected:
  CameraPoseTest() {
    T_R_C_ = Eigen::Translation3d(0.2, 0.0, 0.75) * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());
    frame_.pixels = cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3));
    frame_.camera = camera_info_to_msg(6, 4, 5.0, 5.0, 2.5, 1.5, T_R_C_, kStamp);
    ctx_.set_stamp_ns(kStamp);
  }

  const ImageFrame* fire(const msg::Pose& robot_pose) {
    ctx_.set_input("image", frame_, kStamp);
    ctx_.set_input("robot_pose", robot_pose, kStamp);
    status_ = node_.process(ctx_);
    return ctx_.last_output<ImageFrame>("image");
  }

  CameraPoseNode node_;
  FakeProcessContext ctx_{node_, "camera"};
  Eigen::Isometry3d T_R_C_;
  ImageFrame frame_;
  Status status_;
};

TEST_F(CameraPoseTest, DeclaresTheImageDrivenWiring) {
  const NodeContract& c = node_.contract();
  ASSERT_EQ(c.inputs.size(), 2u);
  EXPECT_EQ(c.find_input("image")->wiring.policy, InputPolicy::kExact);
  EXPECT_EQ(c.find_input("robot_pose")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_TRUE(c.find_input("robot_pose")->wiring.interpolate);
  EXPECT_EQ(c.find_output("image")->type.name, "pushflow.ImageFrame");
}

TEST_F(CameraPoseTest, StampsTheCameraPoseOfTheRobotPoseAndTheMount) {
  const Eigen::Isometry3d T_W_R = pose(1.0, -2.0, 0.4);
  const ImageFrame* out = fire(pose_to_msg(T_W_R, kStamp, "W", "R"));
  ASSERT_TRUE(status_.ok()) << status_.message();
  ASSERT_NE(out, nullptr);
  ASSERT_TRUE(out->camera.has_t_w_c());
  EXPECT_EQ(out->camera.t_w_c().header().frame_id(), "W");
  EXPECT_EQ(out->camera.t_w_c().child_frame_id(), "C");
  EXPECT_EQ(out->camera.t_w_c().header().stamp_ns(), kStamp);
  Eigen::Isometry3d T_W_C;
  ASSERT_TRUE(camera_pose_from_msg(out->camera, &T_W_C).ok());
  EXPECT_TRUE(T_W_C.isApprox(T_W_R * T_R_C_, 1e-12));
  EXPECT_EQ(out->pixels.data, frame_.pixels.data);  // the pixels are shared, not copied
  EXPECT_EQ(out->camera.fx(), 5.0);
}

TEST_F(CameraPoseTest, AMalformedRobotPoseLeavesTheFrameWithoutACameraPoseAndSaysSo) {
  ASSERT_TRUE(stamp_camera_pose(pose(9, 9, 0), kStamp, &frame_.camera).ok());  // a stale one must not survive
  msg::Pose broken = pose_to_msg(pose(1, 0, 0), kStamp, "W", "R");
  broken.mutable_orientation()->set_w(3.0);
  const ImageFrame* out = fire(broken);
  ASSERT_NE(out, nullptr);  // the frame goes on
  EXPECT_FALSE(out->camera.has_t_w_c());
  ASSERT_FALSE(status_.ok());
  EXPECT_NE(status_.message().find("without T_W_C"), std::string::npos) << status_.message();
  EXPECT_NE(status_.message().find("robot_pose"), std::string::npos) << status_.message();
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_EQ(ctx_.metrics().at("frames_without_camera_pose"), 1.0);
}

}  // namespace
}  // namespace pushflow::camera_pose
