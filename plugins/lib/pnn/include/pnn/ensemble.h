#pragma once
// The probabilistic ensemble (PETS style): E networks, each predicting a Gaussian over the standardized one-step
// change of the object state (see push_features.h for what the rows mean).
//
// A member's network has 2 * kTargetDim outputs: the mean, then a raw log-variance that is softly held inside the
// member's learned [min_logvar, max_logvar] with softplus, so that the variance can neither explode nor collapse on
// data the network has not seen:
//   logvar = max_logvar - softplus(max_logvar - raw)
//   logvar = min_logvar + softplus(logvar - min_logvar)
// Inputs and targets are standardized with normalizers stored in the model.

#include "pnn/mlp.h"
#include "pnn/push_features.h"

#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

namespace pushflow::pnn {

struct Normalizer {
  Eigen::VectorXf mean;
  Eigen::VectorXf std;  // strictly positive

  // Mean and standard deviation of each row of `data` (rows x N); deviations below min_std become 1 so that a constant
  // feature passes through unscaled.
  static Normalizer fit(const Eigen::MatrixXf& data, float min_std = 1e-6f);
  static Normalizer identity(int rows);
  Eigen::ArrayXf inv_std() const { return std.array().inverse(); }
};

struct EnsembleMember {
  Mlp net;                     // kFeatureDim -> 2 * kTargetDim
  Eigen::VectorXf max_logvar;  // kTargetDim, standardized target space
  Eigen::VectorXf min_logvar;
};

// Reused buffers for prediction.
struct PredictScratch {
  Eigen::MatrixXf standardized_in;
  Eigen::MatrixXf raw_out;
  Eigen::MatrixXf logvar;
  MlpScratch mlp;
};

class Ensemble {
 public:
  Normalizer input;   // kFeatureDim
  Normalizer target;  // kTargetDim
  std::vector<EnsembleMember> members;
  std::string note;   // free text kept in the model file: how it was trained
  double step_s = 0;  // the control step it was trained at, s; 0 = not recorded (a version 1 model file)

  // A randomly initialized ensemble with the given hidden layer widths (the normalizers are identities).
  template <class Rng>
  static Ensemble random(int num_members, const std::vector<int>& hidden, Activation activation, Rng& rng);

  int num_members() const { return static_cast<int>(members.size()); }

  // Inputs: member index, features (kFeatureDim x N, physical units).
  // Outputs: mean and variance of the one-step change (kTargetDim x N, physical units); variance may be null when
  // only the mean is needed (cheaper).
  void predict(int member, const Eigen::MatrixXf& features, Eigen::MatrixXf* mean, Eigen::MatrixXf* variance,
               PredictScratch* scratch) const;

  // The same in standardized space (what training works on): `standardized_features` are already normalized, and the
  // outputs are the standardized mean and the bounded log-variance.
  void predict_standardized(int member, const Eigen::Ref<const Eigen::MatrixXf>& standardized_features,
                            Eigen::MatrixXf* mean, Eigen::MatrixXf* logvar, MlpScratch* scratch,
                            Eigen::MatrixXf* raw_out) const;

  // Checks every size against the others; returns an empty string when consistent, else what is wrong.
  std::string check_consistency() const;
  // Multiply-adds per column per member (for throughput figures).
  long long macs_per_column() const { return members.empty() ? 0 : members.front().net.macs_per_column(); }
};

template <class Rng>
Ensemble Ensemble::random(int num_members, const std::vector<int>& hidden, Activation activation, Rng& rng) {
  Ensemble e;
  e.input = Normalizer::identity(kFeatureDim);
  e.target = Normalizer::identity(kTargetDim);
  std::vector<int> sizes{kFeatureDim};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(2 * kTargetDim);
  for (int m = 0; m < num_members; ++m) {
    EnsembleMember member;
    member.net = Mlp(sizes, activation);
    member.net.initialize(rng);
    member.max_logvar = Eigen::VectorXf::Constant(kTargetDim, 0.5f);
    member.min_logvar = Eigen::VectorXf::Constant(kTargetDim, -10.0f);
    e.members.push_back(std::move(member));
  }
  return e;
}

}  // namespace pushflow::pnn
