#include "predictor_node.h"

#include "object_pose_prediction.h"

#include <pushflow/testing/fake_process_context.h>
#include <pnn/model_file.h>
#include <pushflow/pushflow.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <unistd.h>

namespace pushflow {
namespace {

using testing::FakeProcessContext;

// A random (untrained) ensemble with realistic normalizers: its mean is some smooth function, which is all the
// node has to reproduce.
std::string write_random_model(pnn::Ensemble* model) {
  std::mt19937 rng(21);
  *model = pnn::Ensemble::random(3, {16, 16}, pnn::Activation::kSilu, rng);
  model->target.std.setConstant(0.05f);
  const std::string path = ::testing::TempDir() + "/predictor_test_" + std::to_string(::getpid()) + ".pnn";
  EXPECT_TRUE(pnn::save_model(*model, path).ok());
  return path;
}

msg::PushState test_state(int64_t stamp_ns) {
  msg::PushState s;
  s.mutable_header()->set_stamp_ns(stamp_ns);
  auto* r = s.mutable_robot();
  r->set_x(1.0);
  r->set_y(0.5);
  r->set_theta(0.3);
  r->set_v(0.4);
  auto* o = s.mutable_object();
  o->set_x(1.6);
  o->set_y(0.7);
  o->set_theta(0.2);
  o->set_vx(0.35);
  o->set_vy(0.1);
  s.set_ready(true);
  return s;
}

// The node with its model file set, and its context.
struct PredictorForTest {
  predictor::PredictorNode node;
  FakeProcessContext ctx{node};
  explicit PredictorForTest(const std::string& model_path) { ctx.set_param("model", model_path); }
};

TEST(Predictor, EmitsThePnnMeanStampedOneStepAhead) {
  pnn::Ensemble model;
  PredictorForTest t(write_random_model(&model));
  ASSERT_TRUE(t.node.open(t.ctx).ok());
  const int64_t stamp = 3'000'000'000;
  msg::Control cmd;
  cmd.set_v(0.5);
  cmd.set_w(-0.2);
  msg::Pose estimate;
  estimate.mutable_position()->set_z(0.19);
  estimate.mutable_orientation()->set_w(1.0);
  t.ctx.set_stamp_ns(stamp);
  t.ctx.set_input("state", test_state(stamp), stamp);
  t.ctx.set_input("cmd_vel", cmd, stamp);
  t.ctx.set_input("estimate", estimate, stamp - 20'000'000);
  ASSERT_TRUE(t.node.process(t.ctx).ok());

  const auto poses = t.ctx.outputs<msg::Pose>("object_pose");
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].first, stamp + 100'000'000);
  const msg::Pose& p = *poses[0].second;
  EXPECT_EQ(p.header().stamp_ns(), stamp + 100'000'000);

  // The same prediction computed directly: mean over members of each member's mean change.
  pnn::StateBatch s(11, 1);
  s << 1.0f, 0.5f, 0.3f, 0.4f, 0.0f, 1.6f, 0.7f, 0.2f, 0.35f, 0.1f, 0.0f;
  pnn::ControlBatch u(2, 1);
  u << 0.5f, -0.2f;
  Eigen::MatrixXf features, mean, variance, sum = Eigen::MatrixXf::Zero(6, 1);
  pnn::encode_features(s, u, &features);
  pnn::PredictScratch scratch;
  for (int m = 0; m < 3; ++m) {
    model.predict(m, features, &mean, &variance, &scratch);
    sum += mean;
  }
  pnn::ObjectBatch expected;
  pnn::apply_targets(s, sum / 3.0f, &expected);
  EXPECT_NEAR(p.position().x(), expected(pnn::kX, 0), 1e-5);
  EXPECT_NEAR(p.position().y(), expected(pnn::kY, 0), 1e-5);
  EXPECT_NEAR(p.position().z(), 0.19, 1e-9);  // lifted from the estimate (eq. 2)
  EXPECT_NEAR(wrap_angle(yaw_of(quaternion_from_msg(p.orientation())) - expected(pnn::kTheta, 0)), 0.0, 1e-5);
  EXPECT_NEAR(p.orientation().x(), 0.0, 1e-9);
  EXPECT_NE(p.position().x(), 1.6);  // the model moved the box
}

TEST(Predictor, WithoutAnEstimateUsesTheConfiguredHeight) {
  pnn::Ensemble model;
  PredictorForTest t(write_random_model(&model));
  t.ctx.set_param("z_m", 0.25);
  ASSERT_TRUE(t.node.open(t.ctx).ok());
  t.ctx.set_input("state", test_state(0), 0);
  t.ctx.set_input("cmd_vel", msg::Control(), 0);
  ASSERT_TRUE(t.node.process(t.ctx).ok());
  const auto poses = t.ctx.outputs<msg::Pose>("object_pose");
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].second->position().z(), 0.25);
}

TEST(Predictor, TheCommandDrivesItAndTheStateIsSampled) {
  predictor::PredictorNode node;
  const NodeContract& c = node.contract();
  ASSERT_NE(c.find_input("cmd_vel"), nullptr);
  EXPECT_EQ(c.find_input("cmd_vel")->wiring.policy, InputPolicy::kExact);
  EXPECT_EQ(c.find_input("state")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_TRUE(c.find_input("state")->required);
  EXPECT_EQ(c.find_input("estimate")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_FALSE(c.find_input("estimate")->required);
}

// A model that records its training step refuses another prediction step, naming both.
TEST(Predictor, OpenRefusesAStepOtherThanTheModels) {
  pnn::Ensemble model;
  write_random_model(&model);
  model.step_s = 0.1;
  const std::string path = ::testing::TempDir() + "/predictor_test_step_" + std::to_string(::getpid()) + ".pnn";
  ASSERT_TRUE(pnn::save_model(model, path).ok());
  PredictorForTest other(path);
  other.ctx.set_param("dt_s", 0.2);
  const Status s = other.node.open(other.ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("parameter dt_s is 0.2 s, but the model " + path + " was trained at a step of 0.1 s"),
            std::string::npos)
      << s.message();
  PredictorForTest same(path);
  same.ctx.set_param("dt_s", 0.1);
  EXPECT_TRUE(same.node.open(same.ctx).ok());
}

TEST(Predictor, StampsWithTheConfiguredStep) {
  pnn::Ensemble model;
  PredictorForTest t(write_random_model(&model));
  t.ctx.set_param("dt_s", 0.2);
  ASSERT_TRUE(t.node.open(t.ctx).ok());
  t.ctx.set_stamp_ns(1'000'000'000);
  t.ctx.set_input("state", test_state(990'000'000), 990'000'000);
  t.ctx.set_input("cmd_vel", msg::Control(), 1'000'000'000);
  ASSERT_TRUE(t.node.process(t.ctx).ok());
  const auto poses = t.ctx.outputs<msg::Pose>("object_pose");
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].first, 1'200'000'000);
}

TEST(Predictor, RefusesBadStatesAndEmitsNothing) {
  pnn::Ensemble model;
  PredictorForTest t(write_random_model(&model));
  ASSERT_TRUE(t.node.open(t.ctx).ok());
  msg::PushState bad = test_state(0);
  bad.mutable_robot()->set_theta(std::nan(""));
  t.ctx.set_input("state", bad, 0);
  t.ctx.set_input("cmd_vel", msg::Control(), 0);
  const Status s = t.node.process(t.ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("robot.theta"), std::string::npos) << s.message();
  EXPECT_TRUE(t.ctx.outputs<msg::Pose>("object_pose").empty());
}

TEST(LiftToPose, KeepsTheTiltOfTheEstimateAndTakesThePredictedYaw) {
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  estimate.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  estimate.translation() << 9, 9, 0.2;
  const Eigen::Isometry3d T = predictor::lift_to_pose(1.0, 2.0, -0.4, estimate);
  EXPECT_NEAR(yaw_of(T.linear()), -0.4, 1e-9);
  EXPECT_NEAR(T.translation().z(), 0.2, 1e-12);
  EXPECT_NEAR(T.translation().x(), 1.0, 1e-12);
  // The tilt about the object's own x axis survives.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
  EXPECT_TRUE(tilt.isApprox(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-9));
}

}  // namespace
}  // namespace pushflow
