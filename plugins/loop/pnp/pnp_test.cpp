#include "pnp_node.h"
#include "pnp_solver/synthetic_scene.h"
#include "pose_conversion.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace pushflow::pnp {
namespace {

using testing::FakeProcessContext;
using namespace pnp_solver;  // the solver the node wraps, and its synthetic scenes

// Frames fire at 1 s; every input carries the frame's time.
constexpr int64_t kStamp = 1'000'000'000;

// A camera 0.6 m above the robot base looking forward and 15 degrees down; the robot somewhere in the world; the
// box 1.6 m ahead of the camera.
struct World {
  Eigen::Isometry3d T_W_R, T_R_C, T_W_O, T_C_O;
  World() {
    T_R_C = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d camera_axes_in_R;  // columns: camera x (right), y (down), z (forward) in the robot frame
    camera_axes_in_R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_R_C.linear() = Eigen::AngleAxisd(15.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                     camera_axes_in_R;
    T_R_C.translation() = Eigen::Vector3d(0.3, 0.0, 0.6);
    T_W_R = Eigen::Isometry3d::Identity();
    T_W_R.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_W_R.translation() = Eigen::Vector3d(2.0, -1.0, 0.0);
    T_W_O = Eigen::Isometry3d::Identity();
    T_W_O.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_W_O.translation() = T_W_R * Eigen::Vector3d(1.9, 0.1, 0.1825);
    T_C_O = (T_W_R * T_R_C).inverse() * T_W_O;
  }
};

// The pairs of `points` with the camera of their frame (K, T_R_C and T_W_C at the frame's time), as a correspondence
// source sends them.
msg::Correspondences to_message(const CorrespondenceSet& points, const msg::CameraInfo& camera) {
  msg::Correspondences m;
  *m.mutable_camera() = camera;
  for (std::size_t i = 0; i < points.size(); ++i) {
    msg::Correspondence* c = m.add_pair();
    c->set_u(points.u_px[i]);
    c->set_v(points.v_px[i]);
    c->set_x(points.x_m[i]);
    c->set_y(points.y_m[i]);
    c->set_z(points.z_m[i]);
  }
  return m;
}

msg::CameraInfo camera_info(const World& world) {
  const PinholeCamera k = SyntheticSceneSpec().camera;
  msg::CameraInfo info;
  info.set_width(640);
  info.set_height(360);
  info.set_fx(k.fx);
  info.set_fy(k.fy);
  info.set_cx(k.cx);
  info.set_cy(k.cy);
  *info.mutable_t_r_c() = to_pose_msg(world.T_R_C, 0, "R", "C");
  EXPECT_TRUE(stamp_camera_pose(world.T_W_R, kStamp, &info).ok());
  return info;
}

Eigen::Isometry3d pose_of(const msg::Pose* pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Status status = pose_from_msg(*pose, "output", &T);
  EXPECT_TRUE(status.ok()) << status.message();
  return T;
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, double angle_rad, double offset_m) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * T.linear();
  out.translation() += offset_m * Eigen::Vector3d(1, -1, 1).normalized();
  return out;
}

class PnpNodeTest : public ::testing::Test {
 protected:
  PnpNodeTest() : ctx_(node_, "pnp") {
    ctx_.set_stamp_ns(kStamp);
    std::mt19937_64 rng(11);
    scene_ = make_box_scene(SyntheticSceneSpec(), world_.T_C_O, rng);
    ctx_.set_input("correspondences", pairs_of(scene_.points), kStamp);
  }

  msg::Correspondences pairs_of(const CorrespondenceSet& points) const {
    return to_message(points, camera_info(world_));
  }
  // A frame's correspondences without a pair (an empty RoI).
  msg::Correspondences no_pairs() const { return pairs_of(CorrespondenceSet()); }

  Status open_and_process() {
    Status s = node_.open(ctx_);
    if (!s.ok()) return s;
    return node_.process(ctx_);
  }

  World world_;
  SyntheticScene scene_;
  PnpNode node_;
  FakeProcessContext ctx_;
};

TEST_F(PnpNodeTest, ContractDeclaresThePortsAndParameters) {
  const NodeContract& c = node_.contract();
  ASSERT_EQ(c.inputs.size(), 2u);  // the camera travels with the pairs: no camera_info, no robot_pose
  EXPECT_EQ(c.inputs[0].name, "correspondences");
  EXPECT_EQ(c.inputs[0].type.name, "pushflow.msg.Correspondences");
  EXPECT_EQ(c.inputs[1].name, "initial_guess");
  EXPECT_FALSE(c.inputs[1].required);
  EXPECT_EQ(c.inputs[1].wiring.policy, InputPolicy::kNearest);
  EXPECT_EQ(c.inputs[1].wiring.tolerance_ns, 1'000'000);
  for (const char* out : {"object_pose", "object_pose_camera", "status", "reprojection_rms_px"}) {
    EXPECT_NE(c.find_output(out), nullptr) << out;
  }
  for (const char* p : {"iterations", "threshold_px", "confidence", "min_correspondences", "min_inliers",
                        "use_initial_guess", "refine", "threshold_cells"}) {
    EXPECT_NE(c.find_param(p), nullptr) << p;
  }
  EXPECT_EQ(std::get<int64_t>(c.find_param("iterations")->default_value), 150);
  EXPECT_EQ(std::get<double>(c.find_param("threshold_px")->default_value), 2.0);
}

TEST_F(PnpNodeTest, RecoversTheWorldPoseThroughTheFramesCameraPose) {
  ASSERT_TRUE(open_and_process().ok());
  const msg::Pose* world = ctx_.last_output<msg::Pose>("object_pose");
  const msg::Pose* camera = ctx_.last_output<msg::Pose>("object_pose_camera");
  const msg::Scalar* status = ctx_.last_output<msg::Scalar>("status");
  ASSERT_TRUE(world && camera && status) << ctx_.log_text();
  EXPECT_EQ(world->header().frame_id(), "W");
  EXPECT_EQ(world->child_frame_id(), "O");
  EXPECT_EQ(world->header().stamp_ns(), ctx_.stamp_ns());
  EXPECT_LT(rotation_error_deg(pose_of(world), world_.T_W_O), 0.5);
  EXPECT_LT(translation_error_m(pose_of(world), world_.T_W_O), 0.01);
  EXPECT_LT(translation_error_m(pose_of(camera), world_.T_C_O), 0.01);
  EXPECT_GT(status->value(), 0.6 * scene_.points.size());
  EXPECT_LT(ctx_.last_output<msg::Scalar>("reprojection_rms_px")->value(), 1.6);
}

TEST_F(PnpNodeTest, WithoutACameraPoseOnlyTheCameraFramePoseIsEmitted) {
  msg::Correspondences pairs = pairs_of(scene_.points);
  pairs.mutable_camera()->clear_t_w_c();
  ctx_.set_input("correspondences", pairs, kStamp);
  ASSERT_TRUE(open_and_process().ok());
  EXPECT_EQ(ctx_.last_output<msg::Pose>("object_pose"), nullptr);
  ASSERT_NE(ctx_.last_output<msg::Pose>("object_pose_camera"), nullptr);
}

TEST_F(PnpNodeTest, TheInitialGuessIsTheOnlyHypothesisWithOneIteration) {
  const Eigen::Isometry3d guess = perturbed(world_.T_C_O, 0.01, 0.01);
  ctx_.set_input("initial_guess", to_pose_msg(guess, 0, "C", "O"), kStamp);
  ctx_.set_param("iterations", int64_t{1});
  ctx_.set_param("refine", false);
  ASSERT_TRUE(open_and_process().ok());
  const msg::Pose* camera = ctx_.last_output<msg::Pose>("object_pose_camera");
  ASSERT_NE(camera, nullptr) << ctx_.log_text();
  EXPECT_LT(translation_error_m(pose_of(camera), guess), 1e-9);  // returned as it came: it was the best
  EXPECT_LT(rotation_error_deg(pose_of(camera), guess), 1e-6);

  // With refinement the same single hypothesis converges to the true pose.
  ctx_.set_param("refine", true);
  ASSERT_TRUE(open_and_process().ok());
  camera = ctx_.last_output<msg::Pose>("object_pose_camera");
  EXPECT_LT(rotation_error_deg(pose_of(camera), world_.T_C_O), 0.5);
  EXPECT_LT(translation_error_m(pose_of(camera), world_.T_C_O), 0.01);
  EXPECT_GT(translation_error_m(guess, world_.T_C_O), 0.009);  // so the guess really was off
}

TEST_F(PnpNodeTest, AWorldFrameGuessIsMovedIntoTheCameraFrame) {
  const Eigen::Isometry3d guess_W = world_.T_W_O;
  ctx_.set_input("initial_guess", to_pose_msg(guess_W, 0, "W", "O"), kStamp);
  ctx_.set_param("iterations", int64_t{1});
  ctx_.set_param("refine", false);
  ASSERT_TRUE(open_and_process().ok());
  const msg::Pose* camera = ctx_.last_output<msg::Pose>("object_pose_camera");
  ASSERT_NE(camera, nullptr) << ctx_.log_text();
  EXPECT_LT(translation_error_m(pose_of(camera), world_.T_C_O), 1e-9);
}

TEST_F(PnpNodeTest, AGuessInAnotherFrameIsRefusedByName) {
  ctx_.set_input("initial_guess", to_pose_msg(world_.T_C_O, 0, "camera", "O"), kStamp);
  ASSERT_TRUE(open_and_process().ok());
  EXPECT_NE(ctx_.log_text().find("initial guess ignored: its frame_id is 'camera'"), std::string::npos)
      << ctx_.log_text();
  EXPECT_NE(ctx_.last_output<msg::Pose>("object_pose_camera"), nullptr);  // solved without it
}

TEST_F(PnpNodeTest, TheGuessIsIgnoredWhenDisabled) {
  const Eigen::Isometry3d guess = perturbed(world_.T_C_O, 0.01, 0.01);
  ctx_.set_input("initial_guess", to_pose_msg(guess, 0, "C", "O"), kStamp);
  ctx_.set_param("refine", false);
  ctx_.set_param("use_initial_guess", false);
  EXPECT_FALSE(node_.options().use_initial_guess);
  ASSERT_TRUE(open_and_process().ok());
  // RANSAC from random samples alone (unrefined): near the truth, and not the guess returned as it came.
  const msg::Pose* camera = ctx_.last_output<msg::Pose>("object_pose_camera");
  ASSERT_NE(camera, nullptr) << "no pose came out: " << ctx_.log_text();
  EXPECT_LT(translation_error_m(pose_of(camera), world_.T_C_O), 0.05);
  EXPECT_GT(translation_error_m(pose_of(camera), guess), 1e-6);
}

void expect_no_pose(const FakeProcessContext& ctx, const std::string& reason) {
  EXPECT_EQ(ctx.last_output<msg::Pose>("object_pose"), nullptr);
  EXPECT_EQ(ctx.last_output<msg::Pose>("object_pose_camera"), nullptr);
  const msg::Scalar* status = ctx.last_output<msg::Scalar>("status");
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->value(), 0.0);
  EXPECT_NE(ctx.log_text().find(reason), std::string::npos) << ctx.log_text();
}

TEST_F(PnpNodeTest, FewerThanSixCorrespondencesGiveNoPose) {
  CorrespondenceSet five;
  for (int i = 0; i < 5; ++i) {
    five.add(scene_.points.u_px[i], scene_.points.v_px[i], scene_.points.x_m[i], scene_.points.y_m[i],
             scene_.points.z_m[i]);
  }
  ctx_.set_input("correspondences", pairs_of(five), kStamp);
  ASSERT_TRUE(open_and_process().ok());
  expect_no_pose(ctx_, "too few correspondences");
}

TEST_F(PnpNodeTest, NaNsGiveNoPose) {
  msg::Correspondences pairs = pairs_of(scene_.points);
  pairs.mutable_pair(42)->set_v(std::numeric_limits<double>::quiet_NaN());
  ctx_.set_input("correspondences", pairs, kStamp);
  ASSERT_TRUE(open_and_process().ok());
  expect_no_pose(ctx_, "non-finite");
}

TEST_F(PnpNodeTest, FramesWithoutAPoseAreCountedByReasonAtClose) {
  msg::Correspondences nan_pairs = pairs_of(scene_.points);
  nan_pairs.mutable_pair(7)->set_u(std::numeric_limits<double>::quiet_NaN());
  ctx_.set_input("correspondences", nan_pairs, kStamp);
  ASSERT_TRUE(open_and_process().ok());
  ctx_.set_input("correspondences", no_pairs(), kStamp + 1);
  ASSERT_TRUE(node_.process(ctx_).ok());
  ctx_.set_input("correspondences", pairs_of(scene_.points), kStamp + 2);
  ASSERT_TRUE(node_.process(ctx_).ok());
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_EQ(ctx_.metrics().at("frames"), 3);
  EXPECT_EQ(ctx_.metrics().at("no_pose"), 2);
  EXPECT_EQ(ctx_.metrics().at("no_pose_non_finite_input"), 1);
  EXPECT_EQ(ctx_.metrics().at("no_pose_too_few_correspondences"), 1);
}

// With 1 px of noise on every pair, 0.1 px explains too few of them; 1 cell of 3 px explains most.
TEST_F(PnpNodeTest, AThresholdInCellsFollowsTheCellSizeThePairsCarry) {
  ctx_.set_param("threshold_px", 0.1);
  ctx_.set_param("min_inliers", int64_t{200});
  ASSERT_TRUE(open_and_process().ok());
  expect_no_pose(ctx_, "no consensus");

  msg::Correspondences pairs = pairs_of(scene_.points);
  pairs.set_cell_px(3.0);
  ctx_.set_input("correspondences", pairs, kStamp);
  ctx_.set_param("threshold_cells", 1.0);
  ASSERT_TRUE(open_and_process().ok());
  const msg::Pose* camera = ctx_.last_output<msg::Pose>("object_pose_camera");
  ASSERT_NE(camera, nullptr) << ctx_.log_text();
  EXPECT_LT(translation_error_m(pose_of(camera), world_.T_C_O), 0.01);
  EXPECT_GT(ctx_.last_output<msg::Scalar>("status")->value(), 0.6 * scene_.points.size());
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_DOUBLE_EQ(ctx_.metrics().at("threshold_px_mean"), 3.0);
  EXPECT_EQ(ctx_.metrics().count("frames_without_cell_px"), 0u);
}

TEST_F(PnpNodeTest, PairsWithoutACellSizeFallBackToThresholdPx) {
  ctx_.set_param("threshold_px", 0.1);
  ctx_.set_param("min_inliers", int64_t{200});
  ctx_.set_param("threshold_cells", 1.0);  // the pairs say no cell_px
  ASSERT_TRUE(open_and_process().ok());
  expect_no_pose(ctx_, "do not say their cell size");
  ctx_.set_input("correspondences", no_pairs(), kStamp + 1);  // empty: not counted as lacking cell_px
  ASSERT_TRUE(node_.process(ctx_).ok());
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_DOUBLE_EQ(ctx_.metrics().at("threshold_px_mean"), 0.1);
  EXPECT_EQ(ctx_.metrics().at("frames_without_cell_px"), 1);
}

TEST_F(PnpNodeTest, DegenerateSetsGiveNoPose) {
  msg::Correspondences pairs = no_pairs();
  for (int i = 0; i < 100; ++i) {
    msg::Correspondence* c = pairs.add_pair();
    c->set_u(100 + i);
    c->set_v(50 + 2 * i);
    c->set_x(0.1);
    c->set_y(0.1);
    c->set_z(0.1);
  }
  ctx_.set_input("correspondences", pairs, kStamp);
  ASSERT_TRUE(open_and_process().ok());
  expect_no_pose(ctx_, "degenerate configuration");
}

TEST_F(PnpNodeTest, PairsWithoutACameraAreAnError) {
  ctx_.set_input("correspondences", to_message(scene_.points, msg::CameraInfo()), kStamp);
  ASSERT_TRUE(node_.open(ctx_).ok());
  const Status s = node_.process(ctx_);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no usable camera"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("focal length"), std::string::npos) << s.message();
  EXPECT_EQ(ctx_.last_output<msg::Scalar>("status")->value(), 0.0);
}

TEST_F(PnpNodeTest, OutOfRangeParametersFailOpen) {
  ctx_.set_param("threshold_px", -1.0);  // the host checks ranges too; the node does not rely on it
  const Status s = node_.open(ctx_);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("threshold_px"), std::string::npos) << s.message();
}

TEST_F(PnpNodeTest, AnUnusableCameraPoseLeavesTheCameraFramePose) {
  msg::Correspondences pairs = pairs_of(scene_.points);
  msg::Quaternion* q = pairs.mutable_camera()->mutable_t_w_c()->mutable_orientation();
  q->set_w(0.0);
  q->set_x(0.0);
  q->set_y(0.0);
  q->set_z(0.0);
  ctx_.set_input("correspondences", pairs, kStamp);
  ASSERT_TRUE(open_and_process().ok());
  EXPECT_EQ(ctx_.last_output<msg::Pose>("object_pose"), nullptr);
  EXPECT_NE(ctx_.last_output<msg::Pose>("object_pose_camera"), nullptr);
  EXPECT_NE(ctx_.log_text().find("camera pose unusable"), std::string::npos) << ctx_.log_text();
}

TEST(PoseConversion, RoundTripsWithAPositiveW) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -2.0, 3.5);
  const msg::Pose m = to_pose_msg(T, 42, "C", "O");
  EXPECT_EQ(m.header().stamp_ns(), 42);
  EXPECT_GE(m.orientation().w(), 0.0);
  Eigen::Isometry3d back;
  const Status status = pose_from_msg(m, "pose", &back);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_LT((back.linear() - T.linear()).norm(), 1e-12);
  EXPECT_LT((back.translation() - T.translation()).norm(), 1e-12);
}

}  // namespace
}  // namespace pushflow::pnp
