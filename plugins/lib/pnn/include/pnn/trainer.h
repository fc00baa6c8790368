#pragma once
// Trains an Ensemble on one-step transitions: Adam on the Gaussian negative log-likelihood of the standardized
// one-step change, plus the PETS regularizer that keeps the learned log-variance bounds tight
// (logvar_bound_weight * (sum max_logvar - sum min_logvar)). Each member sees its own bootstrap resample of the
// training set, which is what makes the members disagree where data is thin.

#include "pnn/ensemble.h"
#include "pnn/step_log.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pushflow::pnn {

struct TrainOptions {
  int num_members = 3;
  std::vector<int> hidden = {64, 64, 64};  // hidden layer widths
  Activation activation = Activation::kSilu;
  int batch_size = 256;
  float learning_rate = 1e-3f;
  float weight_decay = 1e-5f;         // L2 penalty on weights (not biases)
  float logvar_bound_weight = 0.01f;  // weight of the log-variance bound regularizer
  bool bootstrap = true;              // false: every member trains on the whole set (tests, tiny data)
  uint64_t seed = 1;

  // Empty when valid, else what is wrong.
  std::string check() const;
};

class Trainer {
 public:
  // Fits the normalizers on `train` and initializes the members. `train` must outlive the trainer and be non-empty.
  Trainer(const TrainOptions& options, const Transitions& train);

  // One pass over every member's training set in shuffled minibatches. Returns the mean training loss (Gaussian NLL
  // per target element, standardized space, without the regularizer).
  float train_epoch();

  // Mean Gaussian NLL per target element, standardized space, averaged over members.
  float nll(const Transitions& data) const;

  const Ensemble& model() const { return model_; }
  Ensemble* mutable_model() { return &model_; }

 private:
  struct MemberGradients {
    std::vector<DenseLayer> layers;
    Eigen::VectorXf max_logvar, min_logvar;
  };
  struct AdamState {
    MemberGradients m, v;
  };

  // Loss on one minibatch (standardized x: 11 x B, y: 6 x B) for one member; fills its gradients.
  float loss_and_gradients(int member, const Eigen::MatrixXf& x, const Eigen::MatrixXf& y, MemberGradients* grads);
  void adam_update(int member, const MemberGradients& grads);

  TrainOptions options_;
  Ensemble model_;
  Eigen::MatrixXf train_x_, train_y_;            // standardized training set
  std::vector<std::vector<int>> member_indices_;  // bootstrap sample of each member
  std::vector<AdamState> adam_;
  long long adam_steps_ = 0;
  std::mt19937_64 rng_;
  // Forward-pass buffers kept for the backward pass.
  std::vector<Eigen::MatrixXf> pre_, post_;
};

// Standardizes features and targets of a set of transitions with the model's normalizers.
void standardized_data(const Ensemble& model, const Transitions& data, Eigen::MatrixXf* x, Eigen::MatrixXf* y);

}  // namespace pushflow::pnn
