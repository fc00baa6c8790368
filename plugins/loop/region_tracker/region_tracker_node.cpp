#include "region_tracker_node.h"

#include "camera/pinhole_camera.h"
#include "model_card/sha256.h"

#include <pushflow/assets.h>
#include <pushflow/pose_conversions.h>

#include <cmath>

namespace pushflow::region_tracker {

RegionTrackerNode::RegionTrackerNode() {
  image_ = declare_input<ImageFrame>("image", "camera frame (RGB8) with K and, for object_pose, T_W_C; drives the node");
  seed_ = declare_input<msg::Pose>(
      "seed", "the pose to start from: predicted T_W_O (frame_id \"W\") or T_C_O (\"C\"); a new packet seeds the "
              "frame, else the node's last pose does",
      InputWiring::latest_before().optional());
  reseed_ = declare_input<msg::Pose>(
      "reseed", "an absolute pose from another estimator (CNN + PnP) that, when new, seeds the frame instead: T_C_O "
                "(\"C\") or T_W_O (\"W\")",
      InputWiring::latest_before().optional());
  sequence_ = declare_input<msg::Scalar>(
      "sequence", "a sequence id (BOP's scene_id): when its value changes, colours and last pose are forgotten",
      InputWiring::latest_before().optional());
  object_pose_camera_ = declare_output<msg::Pose>("object_pose_camera", "T_C_O");
  object_pose_ = declare_output<msg::Pose>("object_pose", "T_W_O = T_W_C T_C_O; only for frames that carry T_W_C");
  confidence_ = declare_output<msg::Scalar>(
      "confidence", "how well the colour histograms separate box and surroundings along the contour, [0, 1]");
  region_tracking::RegionTrackerOptions& t = options_.tracker;
  bind_param("model", &options_.model, "contour model (.pfcontour, pushflow-contour-model): a path or a shared asset");
  bind_param("mesh", &options_.mesh,
             "the object mesh (PLY) the contour model must have been built from: its SHA-256 is checked");
  bind_param("scales", &options_.scales, "pixels per line segment, coarse to fine, one Gauss-Newton round each");
  bind_param("updates_per_scale", &t.updates_per_scale, "Gauss-Newton steps per scale", {1, 20});
  bind_param("segments_per_side", &t.segments_per_side, "line segments inside and outside the contour", {3, 64});
  bind_param("learning_rate_foreground", &t.learning_rate_foreground, "share of a frame in the box's colours",
             {0.0, 1.0});
  bind_param("learning_rate_background", &t.learning_rate_background,
             "share of a frame in the surroundings' colours", {0.0, 1.0});
  bind_param("min_learning_confidence", &t.min_learning_confidence,
             "a frame teaches the colour histograms only at this confidence or more", {0.0, 1.0});
  bind_param("regularization_rotation", &t.regularization_rotation, "Tikhonov weight of the rotation step, 1/rad^2",
             {0.0, 1e9});
  bind_param("regularization_translation", &t.regularization_translation,
             "Tikhonov weight of the translation step, 1/m^2", {0.0, 1e12});
  bind_param("min_confidence", &options_.min_confidence, "lower: no pose for the frame", {0.0, 1.0});
}

Status RegionTrackerNode::open(Context& ctx) {
  frames_ = poses_ = without_seed_ = low_confidence_ = no_pose_ = by_prediction_ = by_reseed_ = by_last_pose_ = 0;
  sequences_ = 0;
  sequence_id_ = std::nan("");
  confidence_sum_ = 0;
  have_last_ = false;
  std::string model_path, mesh_path, mesh_sha256;
  PF_RETURN_IF_ERROR(resolve_param_path("model", options_.model, &model_path));
  PF_RETURN_IF_ERROR(resolve_param_path("mesh", options_.mesh, &mesh_path));
  PF_RETURN_IF_ERROR(model_card::sha256_file_hex(mesh_path, &mesh_sha256).prepend("parameter 'mesh': "));
  auto model = std::make_shared<region_tracking::ContourModel>();
  PF_RETURN_IF_ERROR(region_tracking::ContourModel::load(model_path, model.get()).prepend("parameter 'model': "));
  PF_CHECK(model->mesh_sha256() == mesh_sha256)
      << "parameter 'model': " << model_path << " was built from a mesh with SHA-256 " << model->mesh_sha256()
      << ", not from " << mesh_path << " (" << mesh_sha256 << "); rebuild it with pushflow-contour-model";
  options_.tracker.scales.clear();
  for (double s : options_.scales) {
    PF_CHECK(s == std::floor(s)) << "parameter 'scales': " << s << " is not a whole number of pixels";
    options_.tracker.scales.push_back(static_cast<int>(s));
  }
  PF_RETURN_IF_ERROR(options_.tracker.validate().prepend("parameters: "));
  ctx.log().debug("contour model {}: {} viewpoints", model_path, model->views().size());
  tracker_ = std::make_unique<region_tracking::RegionTracker>(std::move(model), options_.tracker);
  return Status::Ok();
}

bool RegionTrackerNode::new_pose(ProcessContext& ctx, InputPort<msg::Pose> port, const char* name,
                                 const Eigen::Isometry3d* T_W_C, Eigen::Isometry3d* T_C_O) {
  const msg::Pose* pose = ctx.input(port);
  if (!pose || !ctx.is_new(port)) return false;
  const Status usable = camera::object_pose_in_camera(*pose, name, T_W_C, T_C_O);
  if (!usable.ok()) ctx.log().warn("{} at t={} ns ignored: {}", name, pose->header().stamp_ns(), usable.message());
  return usable.ok();
}

bool RegionTrackerNode::seed_for(ProcessContext& ctx, const Eigen::Isometry3d* T_W_C, Eigen::Isometry3d* T_C_O) {
  if (new_pose(ctx, reseed_, "reseed", T_W_C, T_C_O)) {
    ++by_reseed_;
    return true;
  }
  if (new_pose(ctx, seed_, "seed", T_W_C, T_C_O)) {
    ++by_prediction_;
    return true;
  }
  if (!have_last_) return false;
  *T_C_O = (last_in_world_ && T_W_C) ? T_W_C->inverse() * last_T_W_O_ : last_T_C_O_;
  ++by_last_pose_;
  return true;
}

Status RegionTrackerNode::process(ProcessContext& ctx) {
  const ImageFrame& frame = *ctx.input(image_);
  ++frames_;
  if (const msg::Scalar* sequence = ctx.input(sequence_); sequence && sequence->value() != sequence_id_) {
    sequence_id_ = sequence->value();
    ++sequences_;
    tracker_->reset();
    have_last_ = false;
  }
  camera::PinholeCamera k;
  PF_RETURN_IF_ERROR(camera::camera_from_msg(frame.camera, &k).prepend(
      "frame at t=" + std::to_string(ctx.stamp_ns()) + " ns carries no usable camera: "));
  Eigen::Isometry3d T_W_C;
  bool have_world = false;
  if (frame.camera.has_t_w_c()) {
    if (const Status s = camera_pose_from_msg(frame.camera, &T_W_C); !s.ok()) {
      ctx.log().warn("camera pose unusable, emitting the camera-frame pose only: {}", s.message());
    } else {
      have_world = true;
    }
  }
  Eigen::Isometry3d seed;
  if (!seed_for(ctx, have_world ? &T_W_C : nullptr, &seed)) {
    ++without_seed_;
    return Status::Ok();
  }
  region_tracking::TrackResult result;
  if (const Status s = tracker_->track(frame.pixels, k, seed, &result); !s.ok()) {
    ++no_pose_;
    have_last_ = false;
    ctx.log().warn("no pose at t={} ns: {}", ctx.stamp_ns(), s.message());
    return Status::Ok();
  }
  confidence_sum_ += result.confidence;
  msg::Scalar confidence;
  confidence.set_value(result.confidence);
  ctx.emit(confidence_, std::move(confidence));
  // A frame below the bound gives no pose and leaves the last confident pose as the fallback seed: after a black
  // or smeared frame, whose result is anywhere, the next frame starts where the box was last seen.
  if (result.confidence < options_.min_confidence) {
    ++low_confidence_;
    return Status::Ok();
  }
  have_last_ = true;
  last_T_C_O_ = result.T_C_O;
  last_in_world_ = have_world;
  if (have_world) last_T_W_O_ = T_W_C * result.T_C_O;
  ++poses_;
  ctx.emit(object_pose_camera_, pose_to_msg(result.T_C_O, ctx.stamp_ns(), frames::kCamera, frames::kObject));
  if (have_world) ctx.emit(object_pose_, pose_to_msg(last_T_W_O_, ctx.stamp_ns(), frames::kWorld, frames::kObject));
  return Status::Ok();
}

Status RegionTrackerNode::close(Context& ctx) {
  ctx.record_metric("frames", static_cast<double>(frames_));
  ctx.record_metric("poses", static_cast<double>(poses_));
  ctx.record_metric("frames_without_seed", static_cast<double>(without_seed_));
  ctx.record_metric("low_confidence", static_cast<double>(low_confidence_));
  ctx.record_metric("no_pose", static_cast<double>(no_pose_));
  ctx.record_metric("seeded_by_prediction", static_cast<double>(by_prediction_));
  ctx.record_metric("seeded_by_reseed", static_cast<double>(by_reseed_));
  ctx.record_metric("seeded_by_last_pose", static_cast<double>(by_last_pose_));
  ctx.record_metric("sequences", static_cast<double>(sequences_));
  const int64_t tracked = poses_ + low_confidence_;
  if (tracked > 0) ctx.record_metric("confidence_mean", confidence_sum_ / static_cast<double>(tracked));
  return Status::Ok();
}

}  // namespace pushflow::region_tracker
