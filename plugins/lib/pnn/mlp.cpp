#include "pnn/mlp.h"

namespace pushflow::pnn {

const char* to_string(Activation a) {
  switch (a) {
    case Activation::kRelu: return "relu";
    case Activation::kTanh: return "tanh";
    case Activation::kSilu: return "silu";
  }
  return "?";
}

bool parse_activation(const std::string& name, Activation* a) {
  for (Activation candidate : {Activation::kRelu, Activation::kTanh, Activation::kSilu}) {
    if (name == to_string(candidate)) {
      *a = candidate;
      return true;
    }
  }
  return false;
}

Mlp::Mlp(const std::vector<int>& layer_sizes, Activation activation) : activation_(activation) {
  for (size_t i = 0; i + 1 < layer_sizes.size(); ++i) {
    DenseLayer layer;
    layer.weight = Eigen::MatrixXf::Zero(layer_sizes[i + 1], layer_sizes[i]);
    layer.bias = Eigen::VectorXf::Zero(layer_sizes[i + 1]);
    layers_.push_back(std::move(layer));
  }
}

void apply_activation(Activation a, Eigen::MatrixXf* x) {
  auto v = x->array();
  switch (a) {
    case Activation::kRelu: v = v.max(0.0f); break;
    case Activation::kTanh: v = v.tanh(); break;
    // x * sigmoid(x), written with one vectorized exp.
    case Activation::kSilu: v = v / (1.0f + (-v).exp()); break;
  }
}

void Mlp::forward(const Eigen::Ref<const Eigen::MatrixXf>& in, Eigen::MatrixXf* out, MlpScratch* scratch) const {
  const size_t hidden = layers_.size() - 1;
  scratch->activations.resize(hidden);
  const Eigen::Index n = in.cols();
  for (size_t l = 0; l < layers_.size(); ++l) {
    const DenseLayer& layer = layers_[l];
    Eigen::MatrixXf& dst = l == hidden ? *out : scratch->activations[l];
    dst.resize(layer.weight.rows(), n);
    if (l == 0) {
      dst.noalias() = layer.weight * in;
    } else {
      dst.noalias() = layer.weight * scratch->activations[l - 1];
    }
    dst.colwise() += layer.bias;
    if (l != hidden) apply_activation(activation_, &dst);
  }
}

long long Mlp::macs_per_column() const {
  long long macs = 0;
  for (const DenseLayer& layer : layers_) macs += static_cast<long long>(layer.weight.size());
  return macs;
}

}  // namespace pushflow::pnn
