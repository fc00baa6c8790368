#include "pose_metrics/pose_evaluation.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace pushflow::pose_metrics {

std::vector<InstanceEvaluation> evaluate_instances(const std::vector<BopResult>& results,
                                                   const std::vector<GtPose>& ground_truth, int scene_id, int obj_id,
                                                   const std::vector<Eigen::Vector3d>& model_points_m) {
  std::vector<const BopResult*> candidates;
  for (const BopResult& r : results) {
    if (r.scene_id == scene_id && r.obj_id == obj_id) candidates.push_back(&r);
  }
  std::vector<bool> used(candidates.size(), false);
  std::vector<InstanceEvaluation> out;
  for (const GtPose& gt : ground_truth) {
    if (gt.obj_id != obj_id) continue;
    Eigen::Isometry3d T_gt = Eigen::Isometry3d::Identity();
    T_gt.linear() = gt.R;
    T_gt.translation() = 1e-3 * gt.t_mm;
    InstanceEvaluation e;
    e.im_id = gt.im_id;
    e.add_m = std::numeric_limits<double>::infinity();
    int best = -1;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (used[k] || candidates[k]->im_id != gt.im_id) continue;
      const double add = add_error(candidates[k]->pose_m(), T_gt, model_points_m);
      if (add < e.add_m) {
        e.add_m = add;
        best = static_cast<int>(k);
      }
    }
    if (best >= 0) {
      used[best] = true;
      e.estimated = true;
      e.time_s = candidates[best]->time_s;
    }
    out.push_back(e);
  }
  return out;
}

PoseSummary summarize(const std::vector<InstanceEvaluation>& instances, int scene_id, int obj_id, double diameter_m,
                      const AucOptions& auc_options) {
  PoseSummary s;
  s.scene_id = scene_id;
  s.obj_id = obj_id;
  s.diameter_m = diameter_m;
  s.auc_options = auc_options;
  s.targets = static_cast<int>(instances.size());
  std::vector<double> all, estimated;
  double time_sum = 0.0;
  int timed = 0;
  for (const InstanceEvaluation& e : instances) {
    all.push_back(e.add_m);
    if (!e.estimated) continue;
    estimated.push_back(e.add_m);
    if (e.time_s >= 0.0) {
      time_sum += e.time_s;
      ++timed;
    }
  }
  s.estimated = static_cast<int>(estimated.size());
  if (!estimated.empty()) {
    double sum = 0.0;
    for (double a : estimated) sum += a;
    s.add_mean_m = sum / estimated.size();
    std::sort(estimated.begin(), estimated.end());
    const std::size_t n = estimated.size();
    s.add_median_m = n % 2 ? estimated[n / 2] : 0.5 * (estimated[n / 2 - 1] + estimated[n / 2]);
  }
  s.auc_add = auc_of_add(all, diameter_m, auc_options);
  s.recall_add_01d = bop_add_recall(all, diameter_m);
  if (timed > 0) s.mean_time_s = time_sum / timed;
  return s;
}

std::string summary_to_json(const PoseSummary& s) {
  std::ostringstream os;
  os << std::setprecision(10);
  os << "{\n"
     << "  \"scene_id\": " << s.scene_id << ",\n"
     << "  \"obj_id\": " << s.obj_id << ",\n"
     << "  \"targets\": " << s.targets << ",\n"
     << "  \"estimated\": " << s.estimated << ",\n"
     << "  \"diameter_mm\": " << 1000.0 * s.diameter_m << ",\n"
     << "  \"add_mean_mm\": " << 1000.0 * s.add_mean_m << ",\n"
     << "  \"add_median_mm\": " << 1000.0 * s.add_median_m << ",\n"
     << "  \"auc_add\": " << s.auc_add << ",\n"
     << "  \"auc_add_thresholds_d\": [" << s.auc_options.min_fraction << ", " << s.auc_options.max_fraction << ", "
     << s.auc_options.step_fraction << "],\n"
     << "  \"recall_add_0.1d\": " << s.recall_add_01d << ",\n"
     << "  \"mean_time_s\": " << s.mean_time_s << ",\n"
     << "  \"miou\": ";
  if (s.miou) {
    os << *s.miou;
  } else {
    os << "null";
  }
  os << "\n}\n";
  return os.str();
}

Status write_summary_json(const std::string& path, const PoseSummary& summary) {
  std::ofstream out(path, std::ios::trunc);
  PF_CHECK(out.good()) << "cannot write summary '" << path << "'";
  out << summary_to_json(summary);
  PF_CHECK(out.good()) << "error while writing '" << path << "'";
  return Status::Ok();
}

}  // namespace pushflow::pose_metrics
