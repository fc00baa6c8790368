#include "pnn/propagator.h"

#include <numeric>

namespace pushflow::pnn {

const char* to_string(Propagation p) {
  switch (p) {
    case Propagation::kMean: return "mean";
    case Propagation::kTs1: return "ts1";
    case Propagation::kTsInf: return "tsinf";
  }
  return "?";
}

bool parse_propagation(const std::string& name, Propagation* p) {
  for (Propagation candidate : {Propagation::kMean, Propagation::kTs1, Propagation::kTsInf}) {
    if (name == to_string(candidate)) {
      *p = candidate;
      return true;
    }
  }
  return false;
}

ObjectPropagator::ObjectPropagator(const Ensemble* model, Propagation mode, uint64_t seed)
    : model_(model), mode_(mode), sampler_(seed) {}

void ObjectPropagator::step(const StateBatch& states, const ControlBatch& controls, int num_samples,
                            ObjectBatch* next_objects, Eigen::VectorXf* position_spread) {
  encode_features(states, controls, &features_);
  if (mode_ == Propagation::kMean) {
    step_mean(num_samples, position_spread);
  } else {
    step_sampled(num_samples, position_spread);
  }
  apply_targets(states, targets_, next_objects);
  if (mode_ != Propagation::kMean) {
    // Disagreement of the sampling modes: spread of each sample's particles after the step.
    const int e_count = model_->num_members();
    position_spread->setZero(num_samples);
    for (int row = kX; row <= kY; ++row) {
      for (int s = 0; s < num_samples; ++s) {
        // Two passes: positions are large next to their spread, so E[x^2] - E[x]^2 would cancel badly.
        float mean = 0.0f;
        for (int k = 0; k < e_count; ++k) mean += (*next_objects)(row, k * num_samples + s);
        mean /= static_cast<float>(e_count);
        float sum_sq = 0.0f;
        for (int k = 0; k < e_count; ++k) {
          const float d = (*next_objects)(row, k * num_samples + s) - mean;
          sum_sq += d * d;
        }
        (*position_spread)(s) += sum_sq / static_cast<float>(e_count);
      }
    }
  }
}

void ObjectPropagator::step_mean(int num_samples, Eigen::VectorXf* position_spread) {
  const int e_count = model_->num_members();
  member_positions_.resize(static_cast<size_t>(e_count));
  targets_.setZero(kTargetDim, num_samples);
  for (int e = 0; e < e_count; ++e) {
    model_->predict(e, features_, &mean_, nullptr, &predict_scratch_);
    targets_ += mean_;
    member_positions_[static_cast<size_t>(e)] = mean_.topRows(2);
  }
  targets_ /= static_cast<float>(e_count);
  // Variance across members of the predicted position change = of the predicted position (same start state).
  position_spread->setZero(num_samples);
  for (const Eigen::MatrixXf& p : member_positions_)
    *position_spread += (p - targets_.topRows(2)).colwise().squaredNorm().transpose();
  *position_spread /= static_cast<float>(e_count);
}

void ObjectPropagator::step_sampled(int num_samples, Eigen::VectorXf* position_spread) {
  (void)position_spread;
  const int e_count = model_->num_members();
  const int particles = e_count * num_samples;
  targets_.resize(kTargetDim, particles);
  if (mode_ == Propagation::kTsInf) {
    // Deal each sample's particle slots to the members in a random order (Fisher-Yates per sample).
    column_of_.resize(static_cast<size_t>(particles));
    std::vector<int> order(static_cast<size_t>(e_count));
    for (int s = 0; s < num_samples; ++s) {
      std::iota(order.begin(), order.end(), 0);
      for (int i = e_count - 1; i > 0; --i) std::swap(order[i], order[sampler_.below(static_cast<uint32_t>(i + 1))]);
      for (int e = 0; e < e_count; ++e) column_of_[static_cast<size_t>(e * num_samples + s)] = order[e] * num_samples + s;
    }
  }
  for (int e = 0; e < e_count; ++e) {
    if (mode_ == Propagation::kTs1) {
      member_features_ = features_.middleCols(e * num_samples, num_samples);
    } else {
      member_features_.resize(kFeatureDim, num_samples);
      for (int s = 0; s < num_samples; ++s)
        member_features_.col(s) = features_.col(column_of_[static_cast<size_t>(e * num_samples + s)]);
    }
    model_->predict(e, member_features_, &mean_, &variance_, &predict_scratch_);
    noise_.resize(kTargetDim, num_samples);
    sampler_.fill(noise_);
    mean_.array() += variance_.array().sqrt() * noise_.array();
    for (int s = 0; s < num_samples; ++s) {
      const int column = mode_ == Propagation::kTs1 ? e * num_samples + s
                                                    : column_of_[static_cast<size_t>(e * num_samples + s)];
      targets_.col(column) = mean_.col(s);
    }
  }
}

}  // namespace pushflow::pnn
