#pragma once
// A fully connected network evaluated on a batch: one GEMM per layer, features x batch, column-major.

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace pushflow::pnn {

enum class Activation { kRelu = 0, kTanh = 1, kSilu = 2 };
const char* to_string(Activation a);
// Parses "relu", "tanh" or "silu"; returns false for anything else.
bool parse_activation(const std::string& name, Activation* a);

struct DenseLayer {
  Eigen::MatrixXf weight;  // outputs x inputs
  Eigen::VectorXf bias;    // outputs
};

// Buffers reused between calls so that the hot loop allocates nothing once warm.
struct MlpScratch {
  std::vector<Eigen::MatrixXf> activations;  // one per hidden layer
};

class Mlp {
 public:
  Mlp() = default;
  // Layer sizes from input to output, e.g. {11, 64, 64, 12}; weights are zero until set or initialized.
  Mlp(const std::vector<int>& layer_sizes, Activation activation);

  // Xavier-uniform weights, zero biases.
  template <class Rng>
  void initialize(Rng& rng);

  // Inputs: in (input_size x N). Output: out (output_size x N). The activation follows every layer but the last.
  void forward(const Eigen::Ref<const Eigen::MatrixXf>& in, Eigen::MatrixXf* out, MlpScratch* scratch) const;

  int input_size() const { return layers_.empty() ? 0 : static_cast<int>(layers_.front().weight.cols()); }
  int output_size() const { return layers_.empty() ? 0 : static_cast<int>(layers_.back().weight.rows()); }
  Activation activation() const { return activation_; }
  const std::vector<DenseLayer>& layers() const { return layers_; }
  std::vector<DenseLayer>* mutable_layers() { return &layers_; }
  // Multiply-adds per batch column, for throughput figures.
  long long macs_per_column() const;

 private:
  std::vector<DenseLayer> layers_;
  Activation activation_ = Activation::kSilu;
};

// Applies the activation in place.
void apply_activation(Activation a, Eigen::MatrixXf* x);

template <class Rng>
void Mlp::initialize(Rng& rng) {
  for (DenseLayer& layer : layers_) {
    const float limit = std::sqrt(6.0f / static_cast<float>(layer.weight.rows() + layer.weight.cols()));
    std::uniform_real_distribution<float> uniform(-limit, limit);
    for (Eigen::Index i = 0; i < layer.weight.size(); ++i) layer.weight.data()[i] = uniform(rng);
    layer.bias.setZero();
  }
}

}  // namespace pushflow::pnn
