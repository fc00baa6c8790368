#pragma once
// pnp: the object pose from 2D-3D correspondences (RANSAC + P3P + Levenberg-Marquardt), in the camera and the
// world frame (thesis eq. 8: T_W_O = T_W_R * T_R_C * T_C_O = T_W_C * T_C_O).
//
//   inputs                                    outputs
//   correspondences  msg::Correspondences  ->  object_pose          msg::Pose    T_W_O (frames with T_W_C only)
//   initial_guess    msg::Pose (optional)     object_pose_camera   msg::Pose    T_C_O
//                                             status               msg::Scalar  inlier count, 0 on failure
//                                             reprojection_rms_px  msg::Scalar  over the inliers
//
// Fires on every correspondences packet. The pairs carry the camera of their frame (correspondences.camera: K, and
// T_W_C stamped at capture), so no camera_info or robot pose is wired. The initial guess is the one nearest the
// frame (within 1 ms): T_C_O (header.frame_id "C"), or T_W_O ("W", moved into the camera frame with the frame's
// T_W_C); another frame name is refused with a warning.
//
// On failure (too few or degenerate correspondences, NaNs, no consensus) no pose is emitted, the reason is logged,
// and status carries 0. That is data, not a node error: process() still returns ok. Pairs without a usable camera
// are an error, since nothing can be solved without intrinsics. Metrics recorded at close: frames, no_pose (frames without
// a pose) and no_pose_<reason> per failure reason (too_few_correspondences, non_finite_input, no_consensus, ...),
// and threshold_px_mean, the inlier threshold the frames were solved with.
//
// The inlier threshold is threshold_px, or with threshold_cells > 0 that many cells of the code map the pairs were
// decoded from (correspondences.cell_px): the pairs' error is a fraction of a cell, and a cell covers more pixels
// the finer the camera and the nearer the object, so a threshold in cells holds at any resolution. Pairs that do
// not say their cell size (cell_px 0) fall back to threshold_px.
//
// Threading: the node reuses its solver's scratch buffers across frames, so keep max_concurrency at 1.
//
// Example config:
//   node {
//     name: "pnp"  plugin: "pnp"
//     input { port: "correspondences" from: "zebrapose.correspondences" }
//     param { key: "iterations" value: "150" }
//   }

#include "pnp_solver/correspondence_set.h"
#include "pnp_solver/pnp_ransac.h"

#include <pushflow/pushflow.h>

#include <map>
#include <string>

namespace pushflow::pnp {

class PnpNode : public Node {
 public:
  struct Options {
    pnp_solver::PnpOptions solver;  // iterations, threshold_px, confidence, min_correspondences, min_inliers, refine
    bool use_initial_guess = true;  // score the initial_guess input first when one arrives
    double threshold_cells = 0.0;   // > 0: the threshold is this many code-map cells (correspondences.cell_px)
  };

  PnpNode();
  const Options& options() const { return options_; }
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  // Typed handles, for tests that drive the node through a test double of the context.
  InputPort<msg::Correspondences> correspondences_port() const { return correspondences_; }
  InputPort<msg::Pose> initial_guess_port() const { return initial_guess_; }

 private:
  void emit_status(ProcessContext& ctx, int inliers);
  // threshold_px, or threshold_cells cells of the pairs' code map when both are known.
  double inlier_threshold_px(ProcessContext& ctx, const msg::Correspondences& pairs);

  InputPort<msg::Correspondences> correspondences_;
  InputPort<msg::Pose> initial_guess_;
  OutputPort<msg::Pose> object_pose_;
  OutputPort<msg::Pose> object_pose_camera_;
  OutputPort<msg::Scalar> status_;
  OutputPort<msg::Scalar> reprojection_rms_px_;

  Options options_;
  pnp_solver::PnpOptions solver_options_;  // options_.solver with the graph's seed
  pnp_solver::PnpRansac solver_;
  pnp_solver::PnpResult result_;
  pnp_solver::CorrespondenceSet points_;  // reused frame after frame
  int64_t frames_ = 0;
  int64_t frames_without_cell_px_ = 0;  // threshold_cells set, but the pairs did not say their cell size
  double threshold_px_sum_ = 0.0;       // over the frames solved
  std::map<std::string, int64_t> no_pose_;  // frames without a pose, by the solver's reason
};

}  // namespace pushflow::pnp
