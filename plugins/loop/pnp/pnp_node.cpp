#include "pnp_node.h"

#include "pose_conversion.h"

#include "camera/pinhole_camera.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace pushflow::pnp {

PnpNode::PnpNode() {
  correspondences_ = declare_input<msg::Correspondences>(
      "correspondences",
      "image pixels (u, v) <-> object points (x, y, z) in metres, with the frame's camera (K; T_W_C for the world "
      "pose); drives the node");
  initial_guess_ = declare_input<msg::Pose>(
      "initial_guess", "predicted T_C_O (frame_id \"C\") or T_W_O (frame_id \"W\"), scored first and refined",
      InputWiring::nearest(1'000'000).optional());
  object_pose_ = declare_output<msg::Pose>("object_pose",
                                           "T_W_O = T_W_C T_C_O, stamped with the frame time; only for frames that "
                                           "carry T_W_C");
  object_pose_camera_ = declare_output<msg::Pose>("object_pose_camera", "T_C_O");
  status_ = declare_output<msg::Scalar>("status", "inlier count of the emitted pose; 0 when no pose was found");
  reprojection_rms_px_ = declare_output<msg::Scalar>("reprojection_rms_px", "reprojection RMS over the inliers, px");
  pnp_solver::PnpOptions& solver = options_.solver;
  bind_param("iterations", &solver.max_iterations, "RANSAC hypotheses at most (the initial guess counts)",
             {1, 100000});
  bind_param("threshold_px", &solver.threshold_px, "inlier reprojection threshold, px", {0.1, 100.0});
  bind_param("threshold_cells", &options_.threshold_cells,
             "> 0: the inlier threshold is this many code-map cells (correspondences.cell_px) instead of threshold_px, "
             "so it follows the camera's resolution",
             {0.0, 100.0});
  bind_param("confidence", &solver.confidence,
             "stop once an all-inlier sample was drawn with this probability; 1 runs every iteration", {0.5, 1.0});
  bind_param("min_correspondences", &solver.min_correspondences, "fewer pairs: no pose", {6, 1000000});
  bind_param("min_inliers", &solver.min_inliers, "fewer inliers at the best hypothesis: no pose", {4, 1000000});
  bind_param("use_initial_guess", &options_.use_initial_guess, "score the initial_guess input first when one arrives");
  bind_param("refine", &solver.refine, "Levenberg-Marquardt on the inliers after RANSAC");
}

Status PnpNode::open(Context& ctx) {
  frames_ = 0;
  frames_without_cell_px_ = 0;
  threshold_px_sum_ = 0.0;
  no_pose_.clear();
  solver_options_ = options_.solver;
  solver_options_.seed = ctx.seed();
  std::string error;
  PF_CHECK(solver_options_.IsValid(&error)) << "parameters: " << error;
  return Status::Ok();
}

void PnpNode::emit_status(ProcessContext& ctx, int inliers) {
  msg::Scalar s;
  s.set_value(inliers);
  ctx.emit(status_, std::move(s));
}

double PnpNode::inlier_threshold_px(ProcessContext& ctx, const msg::Correspondences& pairs) {
  // No pairs (an empty RoI) need no threshold: the solver refuses them for their number.
  if (options_.threshold_cells <= 0.0 || pairs.pair_size() == 0) return options_.solver.threshold_px;
  const double cell_px = pairs.cell_px();
  if (cell_px > 0.0 && std::isfinite(cell_px)) return std::max(options_.threshold_cells * cell_px, 1e-3);
  if (++frames_without_cell_px_ == 1) {
    ctx.log().warn("threshold_cells is set but the correspondences at t={} ns do not say their cell size "
                   "(cell_px {}): using threshold_px {} for such frames",
                   ctx.stamp_ns(), cell_px, options_.solver.threshold_px);
  }
  return options_.solver.threshold_px;
}

Status PnpNode::process(ProcessContext& ctx) {
  const msg::Correspondences& pairs = *ctx.input(correspondences_);
  camera::PinholeCamera intrinsics;
  if (Status camera_ok = camera::camera_from_msg(pairs.camera(), &intrinsics); !camera_ok.ok()) {
    emit_status(ctx, 0);
    return camera_ok.prepend("correspondences at t=" + std::to_string(ctx.stamp_ns()) +
                             " ns carry no usable camera (set by the correspondence source from its RoI): ");
  }

  // The camera in the world at the frame time (eq. 8), when the frame carried it.
  Eigen::Isometry3d T_W_C;
  bool have_world = false;
  if (pairs.camera().has_t_w_c()) {
    if (const Status pose_ok = camera_pose_from_msg(pairs.camera(), &T_W_C); !pose_ok.ok()) {
      ctx.log().warn("camera pose unusable, emitting the camera-frame pose only: {}", pose_ok.message());
    } else {
      have_world = true;
    }
  }

  Eigen::Isometry3d guess;
  bool have_guess = false;
  if (options_.use_initial_guess) {
    if (const msg::Pose* g = ctx.input(initial_guess_)) {
      const Status usable = camera::object_pose_in_camera(*g, "initial_guess", have_world ? &T_W_C : nullptr, &guess);
      have_guess = usable.ok();
      if (!have_guess) ctx.log().warn("initial guess ignored: {}", usable.message());
    }
  }

  points_.clear();
  points_.reserve(pairs.pair_size());
  for (const msg::Correspondence& c : pairs.pair()) points_.add(c.u(), c.v(), c.x(), c.y(), c.z());
  solver_options_.threshold_px = inlier_threshold_px(ctx, pairs);
  threshold_px_sum_ += solver_options_.threshold_px;
  solver_.solve(points_, intrinsics, solver_options_, have_guess ? &guess : nullptr, &result_);

  ++frames_;
  if (!result_.ok()) {
    ++no_pose_[to_string(result_.status)];
    ctx.log().warn("no pose at t={} ns ({} correspondences): {}: {}", ctx.stamp_ns(), points_.size(),
                   to_string(result_.status), result_.message);
    emit_status(ctx, 0);
    return Status::Ok();
  }
  ctx.emit(object_pose_camera_, to_pose_msg(result_.T_C_O, ctx.stamp_ns(), frames::kCamera, frames::kObject));
  if (have_world) {
    ctx.emit(object_pose_, to_pose_msg(T_W_C * result_.T_C_O, ctx.stamp_ns(), frames::kWorld, frames::kObject));
  }
  emit_status(ctx, result_.num_inliers());
  msg::Scalar rms;
  rms.set_value(result_.rms_px);
  ctx.emit(reprojection_rms_px_, std::move(rms));
  return Status::Ok();
}

Status PnpNode::close(Context& ctx) {
  int64_t no_pose = 0;
  for (const auto& [reason, n] : no_pose_) {
    no_pose += n;
    std::string name = "no_pose_" + reason;
    for (char& ch : name)
      if (ch == ' ' || ch == '-') ch = '_';
    ctx.record_metric(name, static_cast<double>(n));
  }
  ctx.record_metric("frames", static_cast<double>(frames_));
  if (frames_ > 0) ctx.record_metric("threshold_px_mean", threshold_px_sum_ / static_cast<double>(frames_));
  if (frames_without_cell_px_ > 0) {
    ctx.record_metric("frames_without_cell_px", static_cast<double>(frames_without_cell_px_));
  }
  ctx.record_metric("no_pose", static_cast<double>(no_pose));
  return Status::Ok();
}

}  // namespace pushflow::pnp
