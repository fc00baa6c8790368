#pragma once
// pose_perturb: a pose stream with seeded Gaussian errors added, e.g. a ground-truth pose made into a seed as good as
// the loop's prediction is (graphs/eval_bop_region_tracker.pbtxt).
//
//   pose (Pose, drives) --> pose_perturb --> pose (Pose, same stamp and frames)
//
// The position moves by N(0, translation_sigma_m) along each axis of the parent frame; the orientation turns about
// the pose's own origin by a rotation vector whose components are N(0, rotation_sigma_rad) about the parent's axes
// (with `planar`, only x, y and the yaw about z). The draws come from the graph's seed: a run repeats.
// Metrics at close: poses, translation_error_mean_m, rotation_error_mean_deg (of the errors added).
//
// Example:
//   node { name: "seed" plugin: "pose_perturb"
//          param { key: "translation_sigma_m" value: "0.004" }
//          input { port: "pose" from: "player.object_pose_gt" } }

#include <pushflow/pushflow.h>

#include <cstdint>
#include <random>

namespace pushflow {

class PosePerturb : public Node {
 public:
  struct Options {
    double translation_sigma_m = 0.005;
    double rotation_sigma_rad = 0.02;
    bool planar = false;
  };

  PosePerturb();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  InputPort<msg::Pose> in_;
  OutputPort<msg::Pose> out_;
  Options options_;
  std::mt19937_64 rng_;
  int64_t poses_ = 0;
  double translation_sum_m_ = 0, rotation_sum_rad_ = 0;
};

}  // namespace pushflow
