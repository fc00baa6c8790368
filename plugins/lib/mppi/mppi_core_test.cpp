#include "mppi/mppi.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::mppi {
namespace {

// Test double: a unicycle driven to a point; cost is the squared distance to the goal along the rollout.
class UnicycleToPointForTest : public RolloutEvaluator {
 public:
  Eigen::Vector3f state{0, 0, 0};  // x, y, theta
  Eigen::Vector2f goal{2.0f, 1.0f};
  float dt_s = 0.1f;

  void evaluate(const std::vector<Eigen::Matrix2Xf>& controls, Eigen::VectorXf* costs) override {
    const int k_count = static_cast<int>(controls.front().cols());
    costs->setZero(k_count);
    for (int k = 0; k < k_count; ++k) {
      Eigen::Vector3f s = state;
      for (size_t t = 0; t < controls.size(); ++t) {
        s = step(s, controls[t].col(k));
        (*costs)(k) += (s.head<2>() - goal).squaredNorm();
      }
      (*costs)(k) += 10.0f * (s.head<2>() - goal).squaredNorm();
    }
  }
  Eigen::Vector3f step(const Eigen::Vector3f& s, const Eigen::Vector2f& u) const {
    return {s(0) + u(0) * std::cos(s(2)) * dt_s, s(1) + u(0) * std::sin(s(2)) * dt_s, s(2) + u(1) * dt_s};
  }
};

// Test double: the cost only depends on how far each control is from a fixed target control.
class QuadraticInControlsForTest : public RolloutEvaluator {
 public:
  Eigen::Vector2f target{0.5f, -0.3f};
  void evaluate(const std::vector<Eigen::Matrix2Xf>& controls, Eigen::VectorXf* costs) override {
    costs->setZero(controls.front().cols());
    for (const auto& u : controls) *costs += 20.0f * (u.colwise() - target).colwise().squaredNorm().transpose();
  }
};

TEST(Mppi, DrivesAUnicycleToAPoint) {
  MppiOptions options;
  options.temperature = 0.5;
  ASSERT_TRUE(options.validate().ok());
  Mppi controller(options);
  UnicycleToPointForTest system;
  const float start_distance = (system.state.head<2>() - system.goal).norm();
  for (int i = 0; i < 100; ++i) {
    controller.optimize(system);
    const Eigen::Vector2f u = controller.first_control();
    ASSERT_TRUE((u.array() >= options.u_min.array() - 1e-6f).all() && (u.array() <= options.u_max.array() + 1e-6f).all());
    system.state = system.step(system.state, u);
    controller.shift();
  }
  const float distance = (system.state.head<2>() - system.goal).norm();
  EXPECT_LT(distance, 0.15f) << "from " << start_distance;
}

TEST(Mppi, ConvergesToTheCheapestControlSequence) {
  MppiOptions options;
  options.horizon_steps = 5;
  options.num_samples = 200;
  options.temperature = 2.0;
  options.control_term_fraction = 0.0;  // no pull towards zero: the optimum is exactly the target
  Mppi controller(options);
  QuadraticInControlsForTest system;
  for (int i = 0; i < 100; ++i) controller.optimize(system);
  // The plan starts 0.58 away from the target and ends within the sampling jitter of it (sigma / sqrt(ESS)).
  for (int t = 0; t < options.horizon_steps; ++t)
    EXPECT_LT((controller.nominal().col(t) - system.target).norm(), 0.1f) << "step " << t;
  EXPECT_GT(controller.effective_samples(), 1.0f);
}

// A 4-step controller after three iterations on the quadratic test system, and its plan at that point.
struct FourStepPlanForTest {
  static MppiOptions four_steps() {
    MppiOptions options;
    options.horizon_steps = 4;
    return options;
  }
  FourStepPlanForTest() : controller(four_steps()) {
    QuadraticInControlsForTest system;
    for (int i = 0; i < 3; ++i) controller.optimize(system);
    before = controller.nominal();
  }
  Mppi controller;
  Eigen::Matrix2Xf before;
};

TEST(Mppi, ShiftMovesThePlanOneStepAndRepeatsTheLast) {
  FourStepPlanForTest plan;
  Mppi& controller = plan.controller;
  const Eigen::Matrix2Xf& before = plan.before;
  controller.shift();
  EXPECT_EQ(controller.nominal().col(0), before.col(1));
  EXPECT_EQ(controller.nominal().col(2), before.col(3));
  EXPECT_EQ(controller.nominal().col(3), before.col(3));
}

TEST(Mppi, FractionalShiftResamplesThePlanBetweenSteps) {
  FourStepPlanForTest plan;
  Mppi& controller = plan.controller;
  const Eigen::Matrix2Xf& before = plan.before;
  controller.shift(1.5f);  // e.g. 150 ms between iterations of a 100 ms plan
  EXPECT_TRUE(controller.nominal().col(0).isApprox(0.5f * (before.col(1) + before.col(2))));
  EXPECT_TRUE(controller.nominal().col(1).isApprox(0.5f * (before.col(2) + before.col(3))));
  EXPECT_EQ(controller.nominal().col(2), before.col(3));  // beyond the end: the last control, repeated
  EXPECT_EQ(controller.nominal().col(3), before.col(3));
}

TEST(Mppi, SmoothingAveragesNeighbouringSteps) {
  MppiOptions options;
  options.horizon_steps = 6;
  options.smoothing_window = 3;
  Mppi controller(options);
  QuadraticInControlsForTest system;
  controller.optimize(system);
  // A smoothed plan changes less from step to step than noise of sigma would.
  const Eigen::Matrix2Xf& plan = controller.nominal();
  for (int t = 1; t < options.horizon_steps; ++t) EXPECT_LT(std::abs(plan(0, t) - plan(0, t - 1)), 0.25f);
}

TEST(MppiOptions, RejectsBadValuesNamingTheField) {
  MppiOptions options;
  options.temperature = 0;
  EXPECT_NE(options.validate().message().find("temperature"), std::string::npos);
  options = MppiOptions();
  options.smoothing_window = 2;
  EXPECT_NE(options.validate().message().find("smoothing_window"), std::string::npos);
  options = MppiOptions();
  options.u_min = options.u_max;
  EXPECT_NE(options.validate().message().find("limits"), std::string::npos);
  options = MppiOptions();
  options.num_samples = 1;
  EXPECT_FALSE(options.validate().ok());
}

}  // namespace
}  // namespace pushflow::mppi
