#include "pnn/trainer.h"

#include "pnn/push_features.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace pushflow::pnn {
namespace {

constexpr float kHalfLog2Pi = 0.918938533f;

Eigen::ArrayXXf sigmoid(const Eigen::ArrayXXf& x) { return 1.0f / (1.0f + (-x).exp()); }
Eigen::ArrayXXf softplus(const Eigen::ArrayXXf& x) { return ((-x.abs()).exp() + 1.0f).log() + x.max(0.0f); }

// d activation / d pre-activation, evaluated at the pre-activation z.
Eigen::ArrayXXf activation_slope(Activation a, const Eigen::MatrixXf& z) {
  switch (a) {
    case Activation::kRelu: return (z.array() > 0.0f).cast<float>();
    case Activation::kTanh: return 1.0f - z.array().tanh().square();
    case Activation::kSilu: {
      const Eigen::ArrayXXf s = sigmoid(z.array());
      return s * (1.0f + z.array() * (1.0f - s));
    }
  }
  return Eigen::ArrayXXf::Ones(z.rows(), z.cols());
}

}  // namespace

std::string TrainOptions::check() const {
  std::ostringstream why;
  if (num_members < 1) why << "num_members must be >= 1; ";
  if (hidden.empty()) why << "at least one hidden layer is needed; ";
  for (int w : hidden) {
    if (w < 1) why << "hidden widths must be >= 1; ";
  }
  if (batch_size < 1) why << "batch_size must be >= 1; ";
  if (!(learning_rate > 0)) why << "learning_rate must be positive; ";
  if (!(weight_decay >= 0)) why << "weight_decay must be >= 0; ";
  return why.str();
}

void standardized_data(const Ensemble& model, const Transitions& data, Eigen::MatrixXf* x, Eigen::MatrixXf* y) {
  Eigen::MatrixXf features, targets;
  encode_features(data.states, data.controls, &features);
  encode_targets(data.states, data.next_states, &targets);
  *x = ((features.colwise() - model.input.mean).array().colwise() / model.input.std.array()).matrix();
  *y = ((targets.colwise() - model.target.mean).array().colwise() / model.target.std.array()).matrix();
}

Trainer::Trainer(const TrainOptions& options, const Transitions& train) : options_(options), rng_(options.seed) {
  model_ = Ensemble::random(options.num_members, options.hidden, options.activation, rng_);
  Eigen::MatrixXf features, targets;
  encode_features(train.states, train.controls, &features);
  encode_targets(train.states, train.next_states, &targets);
  model_.input = Normalizer::fit(features);
  model_.target = Normalizer::fit(targets);
  standardized_data(model_, train, &train_x_, &train_y_);

  const int n = static_cast<int>(train.size());
  std::uniform_int_distribution<int> pick(0, n - 1);
  member_indices_.resize(static_cast<size_t>(options.num_members));
  for (auto& indices : member_indices_) {
    indices.resize(static_cast<size_t>(n));
    if (options.bootstrap) {
      for (int& i : indices) i = pick(rng_);
    } else {
      std::iota(indices.begin(), indices.end(), 0);
    }
  }
  adam_.resize(static_cast<size_t>(options.num_members));
  for (int m = 0; m < options.num_members; ++m) {
    for (MemberGradients* slot : {&adam_[static_cast<size_t>(m)].m, &adam_[static_cast<size_t>(m)].v}) {
      for (const DenseLayer& layer : model_.members[static_cast<size_t>(m)].net.layers()) {
        slot->layers.push_back({Eigen::MatrixXf::Zero(layer.weight.rows(), layer.weight.cols()),
                                Eigen::VectorXf::Zero(layer.bias.size())});
      }
      slot->max_logvar = Eigen::VectorXf::Zero(kTargetDim);
      slot->min_logvar = Eigen::VectorXf::Zero(kTargetDim);
    }
  }
}

float Trainer::loss_and_gradients(int member, const Eigen::MatrixXf& x, const Eigen::MatrixXf& y,
                                  MemberGradients* grads) {
  const EnsembleMember& mem = model_.members[static_cast<size_t>(member)];
  const auto& layers = mem.net.layers();
  const size_t count = layers.size();
  pre_.resize(count);
  post_.resize(count);
  for (size_t l = 0; l < count; ++l) {
    const Eigen::MatrixXf& in = l == 0 ? x : post_[l - 1];
    pre_[l].noalias() = layers[l].weight * in;
    pre_[l].colwise() += layers[l].bias;
    if (l + 1 < count) {
      post_[l] = pre_[l];
      apply_activation(mem.net.activation(), &post_[l]);
    }
  }
  const Eigen::Index batch = x.cols();
  const Eigen::ArrayXXf mean = pre_.back().topRows(kTargetDim).array();
  const Eigen::ArrayXXf raw = pre_.back().bottomRows(kTargetDim).array();
  const Eigen::ArrayXXf max_lv = mem.max_logvar.array().replicate(1, batch);
  const Eigen::ArrayXXf min_lv = mem.min_logvar.array().replicate(1, batch);
  const Eigen::ArrayXXf upper = max_lv - softplus(max_lv - raw);
  const Eigen::ArrayXXf logvar = min_lv + softplus(upper - min_lv);
  const Eigen::ArrayXXf inv_var = (-logvar).exp();
  const Eigen::ArrayXXf err = mean - y.array();
  const float scale = 1.0f / static_cast<float>(batch * kTargetDim);
  const float loss = (0.5f * (err.square() * inv_var + logvar)).sum() * scale + kHalfLog2Pi;

  // Backward through the Gaussian NLL and the two soft bounds.
  const Eigen::ArrayXXf d_logvar = 0.5f * (1.0f - err.square() * inv_var) * scale;
  const Eigen::ArrayXXf s_low = sigmoid(upper - min_lv);   // d logvar / d upper
  const Eigen::ArrayXXf s_high = sigmoid(max_lv - raw);    // d upper / d raw
  Eigen::MatrixXf delta(2 * kTargetDim, batch);
  delta.topRows(kTargetDim) = (err * inv_var * scale).matrix();
  delta.bottomRows(kTargetDim) = (d_logvar * s_low * s_high).matrix();
  grads->max_logvar = (d_logvar * s_low * (1.0f - s_high)).rowwise().sum().matrix() +
                      Eigen::VectorXf::Constant(kTargetDim, options_.logvar_bound_weight);
  grads->min_logvar = (d_logvar * (1.0f - s_low)).rowwise().sum().matrix() -
                      Eigen::VectorXf::Constant(kTargetDim, options_.logvar_bound_weight);

  grads->layers.resize(count);
  for (size_t l = count; l-- > 0;) {
    const Eigen::MatrixXf& in = l == 0 ? x : post_[l - 1];
    grads->layers[l].weight.noalias() = delta * in.transpose();
    grads->layers[l].weight += options_.weight_decay * layers[l].weight;
    grads->layers[l].bias = delta.rowwise().sum();
    if (l > 0) {
      Eigen::MatrixXf back = layers[l].weight.transpose() * delta;
      delta = (back.array() * activation_slope(mem.net.activation(), pre_[l - 1])).matrix();
    }
  }
  return loss;
}

void Trainer::adam_update(int member, const MemberGradients& grads) {
  constexpr float kBeta1 = 0.9f, kBeta2 = 0.999f, kEps = 1e-8f;
  const float t = static_cast<float>(adam_steps_);
  const float step = options_.learning_rate * std::sqrt(1.0f - std::pow(kBeta2, t)) / (1.0f - std::pow(kBeta1, t));
  AdamState& s = adam_[static_cast<size_t>(member)];
  auto update = [&](auto& param, auto& m, auto& v, const auto& g) {
    m = kBeta1 * m + (1.0f - kBeta1) * g;
    v = (kBeta2 * v.array() + (1.0f - kBeta2) * g.array().square()).matrix();
    param.array() -= step * m.array() / (v.array().sqrt() + kEps);
  };
  EnsembleMember& mem = model_.members[static_cast<size_t>(member)];
  auto& layers = *mem.net.mutable_layers();
  for (size_t l = 0; l < layers.size(); ++l) {
    update(layers[l].weight, s.m.layers[l].weight, s.v.layers[l].weight, grads.layers[l].weight);
    update(layers[l].bias, s.m.layers[l].bias, s.v.layers[l].bias, grads.layers[l].bias);
  }
  update(mem.max_logvar, s.m.max_logvar, s.v.max_logvar, grads.max_logvar);
  update(mem.min_logvar, s.m.min_logvar, s.v.min_logvar, grads.min_logvar);
}

float Trainer::train_epoch() {
  for (auto& indices : member_indices_) std::shuffle(indices.begin(), indices.end(), rng_);
  const int n = static_cast<int>(train_x_.cols());
  const int batch = std::min(options_.batch_size, n);
  double loss_sum = 0.0;
  int loss_count = 0;
  MemberGradients grads;
  Eigen::MatrixXf x(kFeatureDim, batch), y(kTargetDim, batch);
  for (int start = 0; start + batch <= n; start += batch) {
    ++adam_steps_;
    for (int m = 0; m < options_.num_members; ++m) {
      const std::vector<int>& indices = member_indices_[static_cast<size_t>(m)];
      for (int b = 0; b < batch; ++b) {
        x.col(b) = train_x_.col(indices[static_cast<size_t>(start + b)]);
        y.col(b) = train_y_.col(indices[static_cast<size_t>(start + b)]);
      }
      loss_sum += loss_and_gradients(m, x, y, &grads);
      ++loss_count;
      adam_update(m, grads);
    }
  }
  return loss_count > 0 ? static_cast<float>(loss_sum / loss_count) : 0.0f;
}

float Trainer::nll(const Transitions& data) const {
  Eigen::MatrixXf x, y, mean, logvar, raw;
  standardized_data(model_, data, &x, &y);
  MlpScratch scratch;
  double total = 0.0;
  for (int m = 0; m < model_.num_members(); ++m) {
    model_.predict_standardized(m, x, &mean, &logvar, &scratch, &raw);
    total += (0.5f * ((mean - y).array().square() * (-logvar.array()).exp() + logvar.array())).mean() + kHalfLog2Pi;
  }
  return static_cast<float>(total / model_.num_members());
}

}  // namespace pushflow::pnn
