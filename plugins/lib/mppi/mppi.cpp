#include "mppi/mppi.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushflow::mppi {

Status MppiOptions::validate() const {
  PF_CHECK(horizon_steps >= 1) << "horizon_steps must be >= 1, got " << horizon_steps;
  PF_CHECK(num_samples >= 2) << "num_samples must be >= 2, got " << num_samples;
  PF_CHECK(temperature > 0 && std::isfinite(temperature)) << "temperature must be positive, got " << temperature;
  PF_CHECK((noise_sigma.array() > 0).all() && noise_sigma.allFinite())
      << "noise sigmas must be positive, got [" << noise_sigma(0) << ", " << noise_sigma(1) << "]";
  PF_CHECK((u_min.array() < u_max.array()).all() && u_min.allFinite() && u_max.allFinite())
      << "control limits must satisfy u_min < u_max";
  PF_CHECK(control_term_fraction >= 0 && control_term_fraction <= 1)
      << "control_term_fraction must be in [0, 1], got " << control_term_fraction;
  PF_CHECK(smoothing_window >= 1 && smoothing_window % 2 == 1)
      << "smoothing_window must be odd and >= 1, got " << smoothing_window;
  return Status::Ok();
}

Mppi::Mppi(const MppiOptions& options) : options_(options), rng_(static_cast<uint32_t>(options.seed)) {
  PUSHFLOW_DEMAND(options.validate().ok());
  samples_.assign(static_cast<size_t>(options.horizon_steps), Eigen::Matrix2Xf(2, options.num_samples));
  noise_ = samples_;
  reset();
}

void Mppi::reset() { nominal_ = Eigen::Matrix2Xf::Zero(2, options_.horizon_steps); }

void Mppi::shift(float steps) {
  const int h = options_.horizon_steps;
  const Eigen::Matrix2Xf old = nominal_;
  for (int t = 0; t < h; ++t) {
    const float source = std::min(static_cast<float>(t) + std::max(steps, 0.0f), static_cast<float>(h - 1));
    const int i = static_cast<int>(source);
    const float frac = source - static_cast<float>(i);
    nominal_.col(t) = i + 1 < h ? ((1.0f - frac) * old.col(i) + frac * old.col(i + 1)).eval() : old.col(h - 1);
  }
}

void Mppi::optimize(RolloutEvaluator& evaluator) {
  const int h = options_.horizon_steps, k_count = options_.num_samples;
  const Eigen::Array2f inv_var = options_.noise_sigma.array().square().inverse();
  Eigen::VectorXf control_cost = Eigen::VectorXf::Zero(k_count);
  for (int t = 0; t < h; ++t) {
    Eigen::Matrix2Xf& eps = noise_[static_cast<size_t>(t)];
    Eigen::Matrix2Xf& u = samples_[static_cast<size_t>(t)];
    for (int k = 0; k < k_count; ++k) {
      const Eigen::Vector2f raw = k == 0 ? Eigen::Vector2f::Zero()
                                         : Eigen::Vector2f(options_.noise_sigma(0) * normal_(rng_),
                                                           options_.noise_sigma(1) * normal_(rng_));
      u.col(k) = (nominal_.col(t) + raw).cwiseMax(options_.u_min).cwiseMin(options_.u_max);
      eps.col(k) = u.col(k) - nominal_.col(t);
    }
    control_cost += ((nominal_.col(t).array() * inv_var).matrix().transpose() * eps).transpose();
  }
  evaluator.evaluate(samples_, &costs_);
  PUSHFLOW_DEMAND(costs_.size() == k_count);
  costs_ += static_cast<float>(options_.temperature * options_.control_term_fraction) * control_cost;
  // Non-finite costs (a rollout that diverged) get zero weight.
  min_cost_ = std::numeric_limits<float>::infinity();
  for (int k = 0; k < k_count; ++k) {
    if (std::isfinite(costs_(k))) min_cost_ = std::min(min_cost_, costs_(k));
  }
  if (!std::isfinite(min_cost_)) return;  // nothing to learn from; keep the plan
  weights_.resize(k_count);
  const float inv_lambda = static_cast<float>(1.0 / options_.temperature);
  for (int k = 0; k < k_count; ++k)
    weights_(k) = std::isfinite(costs_(k)) ? std::exp(-(costs_(k) - min_cost_) * inv_lambda) : 0.0f;
  weights_ /= weights_.sum();
  effective_samples_ = 1.0f / weights_.squaredNorm();
  for (int t = 0; t < h; ++t) nominal_.col(t) += noise_[static_cast<size_t>(t)] * weights_;
  if (options_.smoothing_window > 1) smooth();
}

void Mppi::smooth() {
  const int h = options_.horizon_steps, half = options_.smoothing_window / 2;
  const Eigen::Matrix2Xf raw = nominal_;
  for (int t = 0; t < h; ++t) {
    const int begin = std::max(0, t - half), end = std::min(h - 1, t + half);
    nominal_.col(t) = raw.middleCols(begin, end - begin + 1).rowwise().mean();
  }
}

}  // namespace pushflow::mppi
