#include "pnn/ensemble.h"

#include "pnn/push_features.h"

#include <sstream>

namespace pushflow::pnn {

Normalizer Normalizer::fit(const Eigen::MatrixXf& data, float min_std) {
  Normalizer n;
  const float count = static_cast<float>(std::max<Eigen::Index>(data.cols(), 1));
  n.mean = data.rowwise().sum() / count;
  n.std = ((data.colwise() - n.mean).array().square().rowwise().sum() / count).sqrt().matrix();
  for (Eigen::Index i = 0; i < n.std.size(); ++i) {
    if (!(n.std(i) >= min_std)) n.std(i) = 1.0f;
  }
  return n;
}

Normalizer Normalizer::identity(int rows) {
  return {Eigen::VectorXf::Zero(rows), Eigen::VectorXf::Ones(rows)};
}

void Ensemble::predict_standardized(int member, const Eigen::Ref<const Eigen::MatrixXf>& standardized_features,
                                    Eigen::MatrixXf* mean, Eigen::MatrixXf* logvar, MlpScratch* scratch,
                                    Eigen::MatrixXf* raw_out) const {
  const EnsembleMember& m = members[static_cast<size_t>(member)];
  m.net.forward(standardized_features, raw_out, scratch);
  *mean = raw_out->topRows(kTargetDim);
  const auto raw = raw_out->bottomRows(kTargetDim).array();
  // Softplus, vectorized: log(1 + exp(-|x|)) + max(x, 0) never overflows (log1p would not vectorize).
  auto softplus_array = [](const auto& x) { return ((-x.abs()).exp() + 1.0f).log() + x.max(0.0f); };
  const Eigen::ArrayXXf upper =
      (-softplus_array((m.max_logvar.array().replicate(1, raw.cols()) - raw).eval())).colwise() +
      m.max_logvar.array();
  *logvar = (softplus_array((upper.colwise() - m.min_logvar.array()).eval()).colwise() + m.min_logvar.array())
                .matrix();
}

void Ensemble::predict(int member, const Eigen::MatrixXf& features, Eigen::MatrixXf* mean,
                       Eigen::MatrixXf* variance, PredictScratch* scratch) const {
  scratch->standardized_in.resize(features.rows(), features.cols());
  scratch->standardized_in.array() = (features.array().colwise() - input.mean.array()).colwise() * input.inv_std();
  if (variance == nullptr) {
    // Only the mean: skip the log-variance head's bounds.
    members[static_cast<size_t>(member)].net.forward(scratch->standardized_in, &scratch->raw_out, &scratch->mlp);
    mean->resize(kTargetDim, features.cols());
    mean->array() = (scratch->raw_out.topRows(kTargetDim).array().colwise() * target.std.array()).colwise() +
                    target.mean.array();
    return;
  }
  predict_standardized(member, scratch->standardized_in, mean, &scratch->logvar, &scratch->mlp, &scratch->raw_out);
  // Back to physical units: mean * std + mean_target, variance * std^2.
  mean->array() = (mean->array().colwise() * target.std.array()).colwise() + target.mean.array();
  variance->resize(kTargetDim, features.cols());
  variance->array() = scratch->logvar.array().exp().colwise() * target.std.array().square();
}

std::string Ensemble::check_consistency() const {
  std::ostringstream why;
  if (members.empty()) return "the ensemble has no members";
  if (input.mean.size() != kFeatureDim || input.std.size() != kFeatureDim)
    why << "input normalizer has " << input.mean.size() << " rows, expected " << kFeatureDim << "; ";
  if (target.mean.size() != kTargetDim || target.std.size() != kTargetDim)
    why << "target normalizer has " << target.mean.size() << " rows, expected " << kTargetDim << "; ";
  if ((input.std.array() <= 0.0f).any() || (target.std.array() <= 0.0f).any())
    why << "a normalizer has a non-positive standard deviation; ";
  for (size_t m = 0; m < members.size(); ++m) {
    const EnsembleMember& mem = members[m];
    const auto& layers = mem.net.layers();
    if (layers.empty()) {
      why << "member " << m << " has no layers; ";
      continue;
    }
    if (mem.net.input_size() != kFeatureDim)
      why << "member " << m << " takes " << mem.net.input_size() << " inputs, expected " << kFeatureDim << "; ";
    if (mem.net.output_size() != 2 * kTargetDim)
      why << "member " << m << " has " << mem.net.output_size() << " outputs, expected " << 2 * kTargetDim << "; ";
    for (size_t l = 0; l < layers.size(); ++l) {
      if (layers[l].bias.size() != layers[l].weight.rows())
        why << "member " << m << " layer " << l << " bias size does not match its weight rows; ";
      if (l > 0 && layers[l].weight.cols() != layers[l - 1].weight.rows())
        why << "member " << m << " layer " << l << " input size does not match the previous layer; ";
    }
    if (mem.max_logvar.size() != kTargetDim || mem.min_logvar.size() != kTargetDim)
      why << "member " << m << " log-variance bounds do not have " << kTargetDim << " rows; ";
  }
  return why.str();
}

}  // namespace pushflow::pnn
