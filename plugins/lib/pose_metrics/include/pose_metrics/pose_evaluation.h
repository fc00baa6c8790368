#pragma once
// Scores BOP results against BOP ground truth: ADD per annotated instance, then the recall figures and a per-trial
// summary written as JSON.

#include "pose_metrics/bop_ground_truth.h"
#include "pose_metrics/bop_results.h"
#include "pose_metrics/pose_accuracy.h"

#include <pushflow/status.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

struct InstanceEvaluation {
  int im_id = 0;
  bool estimated = false;
  double add_m = 0.0;   // +inf when not estimated
  double time_s = -1.0; // of the matched estimate
};

// For every ground-truth instance of `obj_id` (one scene), the estimate of the same image and object with the
// lowest ADD that no other instance took; instances without one are "not estimated". Results of other scenes or
// objects are ignored.
std::vector<InstanceEvaluation> evaluate_instances(const std::vector<BopResult>& results,
                                                   const std::vector<GtPose>& ground_truth, int scene_id, int obj_id,
                                                   const std::vector<Eigen::Vector3d>& model_points_m);

struct PoseSummary {
  int scene_id = 0;
  int obj_id = 0;
  int targets = 0;             // annotated instances
  int estimated = 0;           // instances with an estimate
  double diameter_m = 0.0;
  double add_mean_m = 0.0;     // over estimated instances (0 when none)
  double add_median_m = 0.0;
  double auc_add = 0.0;        // thesis variant (see pose_accuracy.h), over all targets
  AucOptions auc_options;
  double recall_add_01d = 0.0; // BOP variant, over all targets
  double mean_time_s = -1.0;   // over estimates with a known time; -1 when none
  std::optional<double> miou;  // when RoI boxes were evaluated
};

PoseSummary summarize(const std::vector<InstanceEvaluation>& instances, int scene_id, int obj_id, double diameter_m,
                      const AucOptions& auc_options = AucOptions());

// One JSON object; lengths in millimetres, as in BOP files.
std::string summary_to_json(const PoseSummary& summary);
Status write_summary_json(const std::string& path, const PoseSummary& summary);

}  // namespace pushflow::pose_metrics
