#include "mppi_node.h"

#include <pushflow/testing/fake_process_context.h>
#include <pnn/model_file.h>
#include <pushflow/pushflow.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <unistd.h>

namespace pushflow {
namespace {

using testing::FakeProcessContext;

// A hand-built model of a box glued to the bumper: it moves v * dt along the robot's heading and turns w * dt.
// Each member is the same, written with ReLUs: v = relu(v) - relu(-v).
pnn::Ensemble carried_box_model_for_test(float dt_s) {
  pnn::Ensemble model;
  model.input = pnn::Normalizer::identity(pnn::kFeatureDim);
  model.target = pnn::Normalizer::identity(pnn::kTargetDim);
  pnn::EnsembleMember member;
  member.net = pnn::Mlp({pnn::kFeatureDim, 4, 2 * pnn::kTargetDim}, pnn::Activation::kRelu);
  auto& layers = *member.net.mutable_layers();
  layers[0].weight(0, 9) = 1;   // relu(v)
  layers[0].weight(1, 9) = -1;  // relu(-v)
  layers[0].weight(2, 10) = 1;  // relu(w)
  layers[0].weight(3, 10) = -1;
  layers[1].weight(0, 0) = dt_s;
  layers[1].weight(0, 1) = -dt_s;
  layers[1].weight(2, 2) = dt_s;
  layers[1].weight(2, 3) = -dt_s;
  layers[1].bias.tail(pnn::kTargetDim).setConstant(-20.0f);  // certain
  member.max_logvar = Eigen::VectorXf::Zero(pnn::kTargetDim);
  member.min_logvar = Eigen::VectorXf::Constant(pnn::kTargetDim, -20.0f);
  model.members = {member, member, member};
  return model;
}

std::string write_test_model() {
  const std::string path = ::testing::TempDir() + "/mppi_test_carried_box_" + std::to_string(::getpid()) + ".pnn";
  EXPECT_TRUE(pnn::save_model(carried_box_model_for_test(0.1f), path).ok());
  return path;
}

msg::PushState push_state(double robot_x, double box_x, int64_t stamp_ns) {
  msg::PushState s;
  s.mutable_header()->set_stamp_ns(stamp_ns);
  s.mutable_robot()->set_x(robot_x);
  s.mutable_object()->set_x(box_x);
  s.set_ready(true);
  return s;
}

struct NodeForTest {
  std::unique_ptr<MppiNode> node = std::make_unique<MppiNode>();
  std::unique_ptr<FakeProcessContext> ctx = std::make_unique<FakeProcessContext>(*node);

  explicit NodeForTest(const std::string& model_path) { ctx->set_param("model", model_path); }
  Status open() { return node->open(*ctx); }
  Status step(const msg::PushState& s) {
    ctx->clear_outputs();
    ctx->set_stamp_ns(s.header().stamp_ns());
    ctx->set_input("state", s, s.header().stamp_ns());
    return node->process(*ctx);
  }
  msg::Control last_command() const {
    auto cmds = ctx->outputs<msg::Control>("cmd_vel");
    EXPECT_EQ(cmds.size(), 1u);
    return cmds.empty() ? msg::Control() : *cmds.back().second;
  }
};

TEST(MppiNode, DeclaresItsPorts) {
  NodeForTest t("unused");
  const NodeContract& c = t.node->contract();
  ASSERT_NE(c.find_input("state"), nullptr);
  EXPECT_FALSE(c.find_input("goal_pose")->required);
  EXPECT_EQ(c.find_output("cmd_vel")->type.name, "pushflow.msg.Control");
  EXPECT_EQ(c.find_output("rollout")->type.name, "pushflow.mppi.PlannedRollout");
  EXPECT_EQ(std::get<int64_t>(c.find_param("horizon")->default_value), 20);
  EXPECT_EQ(std::get<int64_t>(c.find_param("samples")->default_value), 150);
}

TEST(MppiNode, OpenFailsWithTheModelPathWhenTheFileIsMissing) {
  NodeForTest t("/nonexistent/model.pnn");
  const Status s = t.open();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/model.pnn"), std::string::npos) << s.message();
}

TEST(MppiNode, NanStateIsRefusedAndTheRobotIsStopped) {
  NodeForTest t(write_test_model());
  ASSERT_TRUE(t.open().ok());
  ASSERT_TRUE(t.step(push_state(0.0, 0.5, 100)).ok());
  EXPECT_GT(t.last_command().v(), 0.0);  // it was pushing
  msg::PushState bad = push_state(0.0, 0.5, 200);
  bad.mutable_object()->set_vx(std::nan(""));
  const Status s = t.step(bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("object.vx"), std::string::npos) << s.message();
  const msg::Control stop = t.last_command();
  EXPECT_EQ(stop.v(), 0.0);
  EXPECT_EQ(stop.w(), 0.0);
  EXPECT_EQ(stop.header().stamp_ns(), 200);
}

TEST(MppiNode, ImplausibleAndNotReadyStatesStopTheRobot) {
  NodeForTest t(write_test_model());
  ASSERT_TRUE(t.open().ok());
  const Status far = t.step(push_state(0.0, 12.0, 100));  // the box 12 m from the robot: an estimation failure
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.message().find("from the robot"), std::string::npos) << far.message();
  EXPECT_EQ(t.last_command().v(), 0.0);
  msg::PushState not_ready = push_state(0.0, 0.5, 200);
  not_ready.set_ready(false);
  EXPECT_TRUE(t.step(not_ready).ok());
  EXPECT_EQ(t.last_command().v(), 0.0);
  EXPECT_EQ(t.last_command().w(), 0.0);
}

TEST(MppiNode, PushesACarriedBoxTowardsTheGoal) {
  NodeForTest t(write_test_model());
  ASSERT_TRUE(t.open().ok());
  // Closed loop against the same carried-box world: the command moves robot and box together.
  double robot_x = 0.0, box_x = 0.5;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(t.step(push_state(robot_x, box_x, 100000000LL * i)).ok());
    const msg::Control u = t.last_command();
    EXPECT_EQ(u.header().stamp_ns(), 100000000LL * i);
    robot_x += 0.1 * u.v();
    box_x += 0.1 * u.v();
    auto rollouts = t.ctx->outputs<mppi::PlannedRollout>("rollout");
    ASSERT_EQ(rollouts.size(), 1u);
    EXPECT_EQ(rollouts[0].second->states.cols(), 21);
    EXPECT_EQ(rollouts[0].second->controls.cols(), 20);
  }
  EXPECT_GT(box_x, 0.5 + 0.8);  // at least 0.4 m/s on average towards the goal at x = 5
}

TEST(MppiNode, CommandsStayWithinTheLimitsTheGraphSets) {
  NodeForTest t(write_test_model());
  t.ctx->set_param("v_max_mps", 0.3);
  t.ctx->set_param("w_max_radps", 0.2);
  t.ctx->set_param("horizon", int64_t{10});
  EXPECT_FLOAT_EQ(t.node->options().v_max_mps, 0.3);
  EXPECT_EQ(t.node->options().mppi.horizon_steps, 10);
  ASSERT_TRUE(t.open().ok());
  double robot_x = 0.0, box_x = 0.5, max_v = 0.0;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(t.step(push_state(robot_x, box_x, 100000000LL * i)).ok());
    const msg::Control u = t.last_command();
    EXPECT_LE(u.v(), 0.3 + 1e-6);
    EXPECT_LE(std::abs(u.w()), 0.2 + 1e-6);
    max_v = std::max(max_v, u.v());
    robot_x += 0.1 * u.v();
    box_x += 0.1 * u.v();
    EXPECT_EQ(t.ctx->outputs<mppi::PlannedRollout>("rollout")[0].second->controls.cols(), 10);
  }
  EXPECT_GT(max_v, 0.2);  // it still pushes, near the lowered limit
}

TEST(MppiNode, StopsForGoodOnceTheBoxIsAtTheGoal) {
  NodeForTest t(write_test_model());
  t.ctx->set_param("goal", std::vector<double>{1.5, 0.0});
  ASSERT_TRUE(t.open().ok());
  double robot_x = 0.0, box_x = 0.5;
  int finished_at = -1;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(t.step(push_state(robot_x, box_x, 100000000LL * i)).ok());
    const msg::Control u = t.last_command();
    if (finished_at < 0 && t.ctx->log_text().find("push finished") != std::string::npos) finished_at = i;
    if (finished_at >= 0) {  // the final command and every one after it: stand still
      EXPECT_EQ(u.v(), 0.0) << "step " << i;
      EXPECT_EQ(u.w(), 0.0) << "step " << i;
    }
    robot_x += 0.1 * u.v();
    box_x += 0.1 * u.v();
  }
  ASSERT_GE(finished_at, 0) << "the push never finished; box at x = " << box_x;
  EXPECT_LT(std::abs(box_x - 1.5), 0.1 + 0.02);  // goal_tolerance_m, plus a step's overshoot at most
}

TEST(PushRollout, PushFinishesAtTheGoalOrWhenItCanGetNoCloser) {
  mppi::PushTask task;
  task.goal_xy_m = Eigen::Vector2f(0.0f, 0.0f);
  // Box positions along a straight plan: from x0, moving by dx per step.
  auto plan = [](float x0, float dx) {
    pnn::StateBatch states = pnn::StateBatch::Zero(pnn::kStateDim, 21);
    for (int t = 0; t <= 20; ++t) states(pnn::kObjectX, t) = x0 + dx * t;
    return states;
  };
  EXPECT_TRUE(mppi::push_finished(task, plan(0.05f, 0.05f)));   // within goal_tolerance_m
  EXPECT_TRUE(mppi::push_finished(task, plan(0.3f, 0.01f)));    // near, and the plan only moves it away
  EXPECT_TRUE(mppi::push_finished(task, plan(0.3f, -0.0005f))); // near, and the plan gains 1 cm < min_progress_m
  EXPECT_FALSE(mppi::push_finished(task, plan(0.3f, -0.01f)));  // near, and still getting closer
  EXPECT_FALSE(mppi::push_finished(task, plan(2.0f, 0.01f)));   // moving away, but far: keep trying
}

TEST(PlannedRollout, CodecRoundTrips) {
  mppi::PlannedRollout r;
  r.dt_s = 0.1f;
  r.cost = 3.5f;
  r.controls = Eigen::Matrix2Xf::Random(2, 4);
  r.states = pnn::StateBatch::Random(11, 5);
  std::string bytes;
  ASSERT_TRUE(PortTraits<mppi::PlannedRollout>::encode(r, &bytes));
  mppi::PlannedRollout back;
  ASSERT_TRUE(PortTraits<mppi::PlannedRollout>::decode(bytes, &back));
  EXPECT_EQ(back.controls, r.controls);
  EXPECT_EQ(back.states, r.states);
  EXPECT_FLOAT_EQ(back.cost, 3.5f);
  EXPECT_FALSE(PortTraits<mppi::PlannedRollout>::decode(bytes.substr(0, 20), &back));
}

TEST(PushRollout, UnicycleStepFollowsTheHeading) {
  pnn::StateBatch s = pnn::StateBatch::Zero(11, 1);
  s(pnn::kRobotTheta, 0) = static_cast<float>(M_PI / 2);
  pnn::ControlBatch u(2, 1);
  u << 1.0f, 0.0f;
  pnn::step_unicycle(u, 0.5f, &s);
  EXPECT_NEAR(s(pnn::kRobotX, 0), 0.0f, 1e-6f);
  EXPECT_NEAR(s(pnn::kRobotY, 0), 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(s(pnn::kRobotV, 0), 1.0f);
}

}  // namespace
}  // namespace pushflow
