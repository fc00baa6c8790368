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

// A model file that records its training step refuses another dt_s, naming both; one that names a folder says so.
TEST(MppiNode, OpenRefusesAStepOtherThanTheModelsAndAFolderAsModel) {
  pnn::Ensemble model = carried_box_model_for_test(0.1f);
  model.step_s = 0.1;
  const std::string path = ::testing::TempDir() + "/mppi_test_step_" + std::to_string(::getpid()) + ".pnn";
  ASSERT_TRUE(pnn::save_model(model, path).ok());
  NodeForTest other(path);
  other.ctx->set_param("dt_s", 0.05);
  const Status s = other.open();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("parameter dt_s is 0.05 s, but the model " + path + " was trained at a step of 0.1 s"),
            std::string::npos)
      << s.message();
  NodeForTest same(path);
  same.ctx->set_param("dt_s", 0.1);
  EXPECT_TRUE(same.open().ok());

  const std::string folder = ::testing::TempDir();
  NodeForTest not_a_file(folder);
  const Status f = not_a_file.open();
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.message().find("parameter model: " + folder + ": is a folder, not a file"), std::string::npos)
      << f.message();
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

namespace pushflow {
namespace {

// The carried-box model with its output layer zeroed: the box never moves, whatever the robot does.
pnn::Ensemble still_box_model_for_test() {
  pnn::Ensemble model = carried_box_model_for_test(0.1f);
  for (auto& member : model.members) {
    auto& layers = *member.net.mutable_layers();
    layers[1].weight.setZero();
  }
  return model;
}

// Geometry for boxes square to the robot (both yaws 0): 0.33 m deep, so flat on the bumper at x_R = 0.66 m.
void set_square_box(NodeForTest* t) { t->ctx->set_param("box_size_m", std::vector<double>{0.33, 0.49}); }

TEST(MppiNode, DrivesBackOntoABoxThatLeftTheBumperFarFromTheGoal) {
  NodeForTest t(write_test_model());
  set_square_box(&t);
  ASSERT_TRUE(t.open().ok());
  ASSERT_TRUE(t.step(push_state(0.0, 0.66, 0)).ok());  // in contact
  ASSERT_TRUE(t.step(push_state(0.0, 0.76, 100000000LL)).ok());  // a 0.1 m gap, 4.2 m from the goal
  const msg::Control u = t.last_command();
  EXPECT_NEAR(u.v(), 0.3, 1e-6);  // recovery_speed_mps, straight at the box
  EXPECT_NEAR(u.w(), 0.0, 1e-6);
  EXPECT_FALSE(u.final());
  EXPECT_NE(t.ctx->log_text().find("driving back onto the box"), std::string::npos);
  // Back on the bumper: MPPI plans again (a rollout goes out with the command).
  ASSERT_TRUE(t.step(push_state(0.05, 0.71, 200000000LL)).ok());
  EXPECT_EQ(t.ctx->outputs<mppi::PlannedRollout>("rollout").size(), 1u);
}

TEST(MppiNode, AGapInsideTheFinishRadiusEndsThePush) {
  NodeForTest t(write_test_model());
  set_square_box(&t);
  t.ctx->set_param("goal", std::vector<double>{1.4, 0.0});
  ASSERT_TRUE(t.open().ok());
  ASSERT_TRUE(t.step(push_state(0.0, 0.66, 0)).ok());
  ASSERT_TRUE(t.step(push_state(0.0, 0.76, 100000000LL)).ok());  // 0.64 m from the goal, inside 0.9 m
  EXPECT_TRUE(t.last_command().final());
  EXPECT_NE(t.ctx->log_text().find("a gap opened at the bumper inside the finish radius"), std::string::npos);
  ASSERT_TRUE(t.step(push_state(0.0, 0.66, 200000000LL)).ok());  // and it stays over
  EXPECT_EQ(t.last_command().v(), 0.0);
  EXPECT_TRUE(t.last_command().final());
}

// The box on the bumper, 1.4 m from a goal ahead and to the left, and no progress for stall_s: MPPI hands over to
// the straight approach, which pushes on and turns left, and ends the push once the box is inside the radius.
TEST(MppiNode, AStalledPushOutsideTheFinishRadiusIsDrivenStraightOnToTheGoal) {
  NodeForTest t(write_test_model());
  set_square_box(&t);
  t.ctx->set_param("goal", std::vector<double>{2.0, 0.5});
  ASSERT_TRUE(t.open().ok());
  int64_t stamp = 0;
  for (; stamp <= 1'400'000'000LL; stamp += 100'000'000LL) {
    ASSERT_TRUE(t.step(push_state(0.0, 0.66, stamp)).ok());
    ASSERT_EQ(t.ctx->outputs<mppi::PlannedRollout>("rollout").size(), 1u) << "MPPI plans until the stall, " << stamp;
  }
  ASSERT_TRUE(t.step(push_state(0.0, 0.66, stamp)).ok());  // 1.5 s without progress
  const msg::Control u = t.last_command();
  EXPECT_FLOAT_EQ(u.v(), 0.3f);  // approach_speed_mps
  EXPECT_FLOAT_EQ(u.w(), 0.3f);  // towards the goal's bearing (0.36 rad), clamped to approach_w_radps
  EXPECT_TRUE(t.ctx->outputs<mppi::PlannedRollout>("rollout").empty());
  EXPECT_NE(t.ctx->log_text().find("pushing straight for the goal"), std::string::npos) << t.ctx->log_text();
  ASSERT_TRUE(t.step(push_state(0.4, 1.06, stamp + 100'000'000LL)).ok());  // still 1.07 m out: on with the approach
  EXPECT_FALSE(t.last_command().final());
  EXPECT_TRUE(t.ctx->outputs<mppi::PlannedRollout>("rollout").empty());
  ASSERT_TRUE(t.step(push_state(1.0, 1.66, stamp + 200'000'000LL)).ok());  // 0.60 m: inside the 0.9 m radius
  EXPECT_TRUE(t.last_command().final());
  EXPECT_NE(t.ctx->log_text().find("the approach brought the box inside the finish radius"), std::string::npos);
}

TEST(MppiNode, RefusesARejoinGapAboveTheSeparationGap) {
  NodeForTest t(write_test_model());
  t.ctx->set_param("rejoin_gap_m", 0.05);
  t.ctx->set_param("separation_gap_m", 0.03);
  const Status s = t.open();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("rejoin_gap_m"), std::string::npos) << s.message();
}

TEST(PushRollout, SeparationCostChargesTheBumperLeavingTheBox) {
  const pnn::Ensemble model = still_box_model_for_test();
  mppi::PushTask task;
  task.geometry.box_half_size_m << 0.165f, 0.245f;  // square to the robot, flat on the bumper at 0.66 m
  task.contact_offset_m << 0.66f, 0.0f;
  mppi::PushState state = mppi::PushState::Zero();
  state(pnn::kObjectX) = 0.66f;
  // Sample 0 stands still, sample 1 backs away at 0.2 m/s for the whole horizon (gap 0.02 m more every step).
  std::vector<Eigen::Matrix2Xf> controls(20, Eigen::Matrix2Xf::Zero(2, 2));
  for (auto& u : controls) u(0, 1) = -0.2f;
  auto cost_of = [&](float separation) {
    mppi::PushTask t = task;
    t.weights.separation = separation;
    mppi::PushRolloutEvaluator evaluator(&model, pnn::Propagation::kMean, 1);
    evaluator.set_task(t);
    evaluator.set_state(state);
    Eigen::VectorXf costs;
    evaluator.evaluate(controls, &costs);
    return costs;
  };
  const Eigen::VectorXf without = cost_of(0.0f), with = cost_of(100.0f);
  EXPECT_FLOAT_EQ(with(0), without(0));  // in contact all along: no charge
  // sum over t = 1..20 of (0.02 t)^2 = 1.148 m^2, times 100.
  EXPECT_NEAR(with(1) - without(1), 114.8f, 1.0f);
}

}  // namespace
}  // namespace pushflow
