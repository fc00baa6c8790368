#pragma once
// Pose accuracy metrics of the thesis (section 4.2) and of the BOP benchmark.
//
//   ADD = mean_i || (R x_i + t) - (R~ x_i + t~) ||   over the model points x_i           (thesis eq. 9)
//   recall(tau)        = fraction of estimates with ADD < tau
//   AUC of ADD (thesis) = mean of recall(f d) over f = 0.02, 0.03, ..., 0.10  (d: object diameter; the text says
//                         "1% up to 10%", its evaluation used 0.02..0.10; both ends are options)
//   BOP recall          = recall(0.1 d), the "ADD 0.1d" accuracy
// A missing estimate counts with an infinite ADD: it lowers every recall.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace pushflow::pose_metrics {

// ADD in the units of the points and translations.
double add_error(const Eigen::Isometry3d& T_estimate, const Eigen::Isometry3d& T_truth,
                 const std::vector<Eigen::Vector3d>& model_points);

// The fraction of errors strictly below `threshold`; 0 for an empty list.
double recall_below(const std::vector<double>& errors, double threshold);

struct AucOptions {
  double min_fraction = 0.02;  // of the diameter
  double max_fraction = 0.10;
  double step_fraction = 0.01;
};

// Mean recall over the thresholds min_fraction * d, ..., max_fraction * d (inclusive).
double auc_of_add(const std::vector<double>& errors, double diameter, const AucOptions& options = AucOptions());

// BOP's ADD accuracy: recall at 0.1 d.
inline double bop_add_recall(const std::vector<double>& errors, double diameter) {
  return recall_below(errors, 0.1 * diameter);
}

}  // namespace pushflow::pose_metrics
