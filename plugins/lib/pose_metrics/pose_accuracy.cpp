#include "pose_metrics/pose_accuracy.h"

#include <cmath>

namespace pushflow::pose_metrics {

double add_error(const Eigen::Isometry3d& T_estimate, const Eigen::Isometry3d& T_truth,
                 const std::vector<Eigen::Vector3d>& model_points) {
  if (model_points.empty()) return 0.0;
  double sum = 0.0;
  for (const Eigen::Vector3d& x : model_points) sum += (T_estimate * x - T_truth * x).norm();
  return sum / static_cast<double>(model_points.size());
}

double recall_below(const std::vector<double>& errors, double threshold) {
  if (errors.empty()) return 0.0;
  int hits = 0;
  for (double e : errors) hits += e < threshold;  // NaN and +inf never count
  return static_cast<double>(hits) / static_cast<double>(errors.size());
}

double auc_of_add(const std::vector<double>& errors, double diameter, const AucOptions& options) {
  // Integer steps avoid accumulating 0.01 and missing the last threshold to rounding.
  const int steps = static_cast<int>(std::lround((options.max_fraction - options.min_fraction) /
                                                 options.step_fraction));
  double sum = 0.0;
  for (int k = 0; k <= steps; ++k) {
    sum += recall_below(errors, (options.min_fraction + k * options.step_fraction) * diameter);
  }
  return sum / (steps + 1);
}

}  // namespace pushflow::pose_metrics
