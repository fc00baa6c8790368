#pragma once
// Model Predictive Path Integral control (Williams et al.), the sampling core, independent of what is controlled.
//
// Each iteration perturbs the nominal control sequence (horizon H, 2-D controls [v, w]) with Gaussian noise into K
// sampled sequences, clamps them to the control limits, asks a RolloutEvaluator for their costs, and moves the
// nominal sequence to the exponentially weighted average:
//
//   cost_k  += gamma * sum_t u_t^T Sigma^-1 eps_{t,k}             (the information-theoretic control term)
//   w_k      = exp(-(cost_k - min_j cost_j) / lambda) / sum
//   u_t     += sum_k w_k eps_{t,k}                                 (eps after clamping)
//
// with gamma = control_term_fraction * lambda. The term acts like a control penalty (lambda/2) u^T Sigma^-1 u; the
// full term (fraction 1) is the textbook form, smaller fractions let the task's own costs set how much effort is
// worth (gamma = lambda (1 - alpha) in Williams et al. 2018).
//
// Sample 0 is the nominal sequence itself (no noise), so a good plan is never lost to unlucky noise. After an
// iteration, first_control() is sent and shift() moves the plan one step for the next iteration (warm start).
//
// Threading: thread-compatible.

#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace pushflow::mppi {

struct MppiOptions {
  int horizon_steps = 20;                        // H
  int num_samples = 150;                         // K, sample 0 included
  double temperature = 0.3;                      // lambda: lower concentrates the average on the best samples
  Eigen::Vector2f noise_sigma{0.15f, 0.3f};      // standard deviation of [v m/s, w rad/s] perturbations
  Eigen::Vector2f u_min{-0.2f, -1.0f};           // control limits [v, w]
  Eigen::Vector2f u_max{0.8f, 1.0f};
  double control_term_fraction = 0.1;            // gamma / lambda, in [0, 1]
  int smoothing_window = 1;                      // odd; > 1 averages the updated plan over this many steps
  uint64_t seed = 1;

  // Ok, or an error naming the first bad field.
  Status validate() const;
};

// Costs of sampled control sequences, for the system under control from its current state.
class RolloutEvaluator {
 public:
  virtual ~RolloutEvaluator() = default;
  // Inputs: controls[t] is the 2 x K matrix of every sample's control at step t (t < H).
  // Output: costs (K), resized by the callee; lower is better. Must be finite for at least one sample.
  virtual void evaluate(const std::vector<Eigen::Matrix2Xf>& controls, Eigen::VectorXf* costs) = 0;
};

class Mppi {
 public:
  explicit Mppi(const MppiOptions& options);  // options must validate

  // One sampling iteration against the evaluator (which knows the current state).
  void optimize(RolloutEvaluator& evaluator);
  // The plan's first control, to apply now.
  Eigen::Vector2f first_control() const { return nominal_.col(0); }
  // The plan: 2 x H, column t applied during step t.
  const Eigen::Matrix2Xf& nominal() const { return nominal_; }
  // Warm start: drops the first control and repeats the last one. shift(s) moves the plan by s steps (s >= 0, may be
  // fractional: the plan is resampled linearly), for iterations that do not come exactly one step apart.
  void shift(float steps = 1.0f);
  // Forgets the plan (all zero controls).
  void reset();
  const MppiOptions& options() const { return options_; }

  // Diagnostics of the last iteration.
  float min_cost() const { return min_cost_; }
  float effective_samples() const { return effective_samples_; }  // 1 / sum w^2

 private:
  void smooth();

  MppiOptions options_;
  Eigen::Matrix2Xf nominal_;
  std::vector<Eigen::Matrix2Xf> samples_;  // per step, 2 x K
  std::vector<Eigen::Matrix2Xf> noise_;    // per step, 2 x K (after clamping)
  Eigen::VectorXf costs_, weights_;
  std::mt19937 rng_;
  std::normal_distribution<float> normal_{0.0f, 1.0f};
  float min_cost_ = 0, effective_samples_ = 0;
};

}  // namespace pushflow::mppi
