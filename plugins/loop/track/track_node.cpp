#include "track_node.h"

#include "camera/pinhole_camera.h"
#include "object_model/triangle_mesh.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pushflow::track {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The planar (x, y, yaw) of a T_W_O.
Eigen::Vector3d planar(const Eigen::Isometry3d& T_W_O) {
  return Eigen::Vector3d(T_W_O.translation().x(), T_W_O.translation().y(),
                         yaw_of(Eigen::Quaterniond(T_W_O.linear())));
}
// ... of a pose message; NaN where it is malformed.
Eigen::Vector3d planar(const msg::Pose& pose) {
  Eigen::Isometry3d T_W_O;
  return pose_from_msg(pose, "pose", &T_W_O).ok() ? planar(T_W_O) : Eigen::Vector3d::Constant(NAN);
}

msg::Scalar scalar(double value) {
  msg::Scalar s;
  s.set_value(value);
  return s;
}

// The sampled input when it is the frame's own (pnp emits its poses before its status), else null.
const msg::Pose* frame_pose(ProcessContext& ctx, const InputPort<msg::Pose>& port) {
  const auto stamp = ctx.input_stamp_ns(port);
  return stamp && *stamp == ctx.stamp_ns() ? ctx.input(port) : nullptr;
}

}  // namespace

TrackNode::TrackNode() {
  status_ = declare_input<msg::Scalar>("status", "pnp.status: the frame's inlier count, 0 when no pose; drives the node");
  correspondences_ = declare_input<msg::Correspondences>(
      "correspondences", "the frame's 2D-3D pairs with its camera: their number and the CNN's mask cells");
  object_pose_ = declare_input<msg::Pose>("object_pose", "pnp's T_W_O; used when it is the frame's own",
                                          InputWiring::latest_before().optional());
  object_pose_camera_ = declare_input<msg::Pose>(
      "object_pose_camera", "pnp's T_C_O; its silhouette is compared with the mask", InputWiring::latest_before().optional());
  prediction_ = declare_input<msg::Pose>("prediction", "the loop's predicted T_W_O (a back edge from the predictor)",
                                         InputWiring::latest_before().optional());
  episode_ = declare_input<msg::EpisodeEvent>("episode", "episode events; a new START goes back to searching",
                                              InputWiring::latest_before().optional());
  out_ = declare_output<msg::Pose>("object_pose", "the confident poses of a track, T_W_O");
  state_ = declare_output<msg::Scalar>("state", "the track's state after each frame: 0 searching, 1 tracking, 2 lost");
  confidence_ = declare_output<msg::Scalar>("confidence", "each frame's confidence in [0, 1]; 1: every check passes");
  track_ = declare_output<msg::Scalar>("track", "the track's number (1, 2, ...), with the first pose of each track");
  detect_ = declare_output<msg::Scalar>(
      "detect", "1 while the next frame needs the full-frame detector (searching, lost, or a track without a "
                "prediction of its own yet), else 0");

  TrackOptions& t = options_.track;
  bind_param("min_inliers", &t.min_inliers, "a confident frame has at least this many PnP inliers", {0, 1000000});
  bind_param("min_inlier_ratio", &t.min_inlier_ratio, "... and at least this ratio of inliers to pairs", {0.0, 1.0});
  bind_param("min_mask_iou", &t.min_mask_iou, "... and at least this IoU of the CNN's mask with the pose's silhouette",
             {0.0, 1.0});
  bind_param("max_innovation_m", &t.max_innovation_m,
             "... and, while tracking, a position at most this far from the prediction (plane), m", {1e-6, kInf});
  bind_param("max_innovation_rad", &t.max_innovation_rad, "... and a yaw at most this far from it, rad",
             {1e-6, kInf});
  bind_param("acquire_frames", &t.acquire_frames,
             "confident frames in a row, each consistent with the one before, that start a track", {1, 1000});
  bind_param("lose_after_s", &t.lose_after_s,
             "a track with no confident frame for this long is lost at its next frame that is not confident, s",
             {0.0, 1e6});
  bind_param("search_after_s", &t.search_after_s,
             "a lost track not re-acquired for this long goes back to searching (the prediction forgotten), s",
             {0.0, 1e6});
  bind_param("model", &options_.model,
             "object model PLY whose bounding box is the silhouette: a path or a shared asset name (pushflow/assets.h)");
  bind_param("model_metres_per_unit", &options_.model_metres_per_unit, "metres per model unit", {1e-6, 1e3});
  bind_param("no_track_warn_s", &options_.no_track_warn_s,
             "while no track has the box, a warning every this many seconds of frames with the best frame's "
             "evidence against the bounds (0: none), s",
             {0.0, 1e6});
}

Status TrackNode::open(Context& ctx) {
  object_model::TriangleMesh mesh;
  std::string path;
  PF_RETURN_IF_ERROR(
      object_model::read_object_model(options_.model, options_.model_metres_per_unit, "model", &mesh, &path));
  corners_O_ = mesh.bounding_box_corners_m();
  machine_.emplace(options_.track);
  robot_motion_.clear();
  track_start_ns_.reset();
  tracks_ = 0;
  untracked_since_ns_.reset();
  ctx.log().info("silhouettes from the bounding box of {}", path);
  return Status::Ok();
}

double TrackNode::mask_iou(const msg::Correspondences& pairs, const msg::Pose& pose_C_O) const {
  camera::PinholeCamera camera;
  Eigen::Isometry3d T_C_O;
  const double cell = pairs.cell_px();
  if (pairs.pair_size() == 0 || !(cell > 0.0) || !camera::camera_from_msg(pairs.camera(), &camera).ok() ||
      camera.width <= 0 || camera.height <= 0 || !pose_from_msg(pose_C_O, "object_pose_camera", &T_C_O).ok()) {
    return 0.0;
  }
  std::vector<cv::Point2f> corners;
  for (const Eigen::Vector3d& p_O : corners_O_) {
    const Eigen::Vector3d p_C = T_C_O * p_O;
    if (!(p_C.z() > 1e-3)) return 0.0;  // a silhouette that reaches behind the camera: no agreement claimed
    const Eigen::Vector2d uv = camera.project(p_C);
    corners.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  std::vector<cv::Point2f> hull, silhouette;
  cv::convexHull(corners, hull);
  const float w = camera.width - 0.5f, h = camera.height - 0.5f;  // the image's outer edge (pixel centres at integers)
  const std::vector<cv::Point2f> image = {{-0.5f, -0.5f}, {w, -0.5f}, {w, h}, {-0.5f, h}};
  const double silhouette_area = cv::intersectConvexConvex(hull, image, silhouette, true);
  if (silhouette.size() < 3 || !(silhouette_area > 0.0)) return 0.0;

  int inside = 0;
  for (const msg::Correspondence& c : pairs.pair()) {
    inside += cv::pointPolygonTest(silhouette, cv::Point2f(static_cast<float>(c.u()), static_cast<float>(c.v())),
                                   false) >= 0;
  }
  const double cell_area = cell * cell;
  const double intersection = inside * cell_area;
  const double mask_area = pairs.pair_size() * cell_area;
  return std::clamp(intersection / (mask_area + silhouette_area - intersection), 0.0, 1.0);
}

Status TrackNode::process(ProcessContext& ctx) {
  const int64_t t = ctx.stamp_ns();
  const msg::EpisodeEvent* episode = ctx.input(episode_);
  if (episode && ctx.is_new(episode_) && episode->kind() == msg::EpisodeEvent::START) {
    machine_->reset();
    track_start_ns_.reset();
    untracked_since_ns_.reset();
  }

  const msg::Correspondences& pairs = *ctx.input(correspondences_);
  robot_motion_.add_frame(t, pairs.camera());
  FrameEvidence frame;
  frame.inliers = static_cast<int>(std::lround(ctx.input(status_)->value()));
  frame.correspondences = pairs.pair_size();
  const msg::Pose* pose = frame_pose(ctx, object_pose_);
  const msg::Pose* pose_camera = frame_pose(ctx, object_pose_camera_);
  if (pose && frame.inliers > 0) {
    frame.has_pose = true;
    frame.pose = planar(*pose);
    frame.mask_iou = pose_camera ? mask_iou(pairs, *pose_camera) : 0.0;
  }
  // Only a prediction made within the current track is one to be compared with.
  const msg::Pose* prediction = ctx.input(prediction_);
  const auto prediction_ns = ctx.input_stamp_ns(prediction_);
  const auto own_prediction = [&] { return prediction && track_start_ns_ && *prediction_ns > *track_start_ns_; };
  Eigen::Isometry3d T_W_O_predicted;
  if (own_prediction() && pose_from_msg(*prediction, "prediction", &T_W_O_predicted).ok()) {
    frame.prediction = planar(robot_motion_.carry(T_W_O_predicted, *prediction_ns, t));
  }

  const TrackState before = machine_->state();
  const TrackStep step = machine_->update(t, frame);
  if (ctx.log().should_log(spdlog::level::debug)) {
    const Eigen::Vector2d d = frame.prediction ? innovation(frame.pose, *frame.prediction) : Eigen::Vector2d(NAN, NAN);
    ctx.log().debug("frame at {} ns: {} inliers of {} pairs, mask IoU {:.2f}, innovation {:.3f} m {:.3f} rad, "
                    "confidence {:.2f}, {}", t, frame.inliers, frame.correspondences, frame.mask_iou, d(0), d(1),
                    step.confidence, to_string(step.state));
  }
  if (step.state != before) {
    ctx.log().info("{} at t={:.3f} s (confidence {:.2f})", to_string(step.state), 1e-9 * t, step.confidence);
  }
  if (step.new_track) {
    track_start_ns_ = t;
    ctx.emit(track_, scalar(static_cast<double>(++tracks_)));
  }
  if (step.pass_pose) ctx.emit(out_, *pose);
  warn_while_untracked(ctx, frame, step);
  ctx.emit(state_, scalar(static_cast<int>(step.state)));
  ctx.emit(detect_, scalar(step.state != TrackState::kTracking || !own_prediction()));
  ctx.emit(confidence_, scalar(step.confidence));
  return Status::Ok();
}

void TrackNode::warn_while_untracked(ProcessContext& ctx, const FrameEvidence& frame, const TrackStep& step) {
  const int64_t t = ctx.stamp_ns();
  if (step.state == TrackState::kTracking || options_.no_track_warn_s <= 0.0) {
    untracked_since_ns_.reset();
    return;
  }
  const auto period_ns = static_cast<int64_t>(1e9 * options_.no_track_warn_s);
  if (!untracked_since_ns_) {
    untracked_since_ns_ = t;
    warn_at_ns_ = t + period_ns;
    best_confidence_ = -1.0;
  }
  if (step.confidence > best_confidence_) {
    best_ = frame;
    best_confidence_ = step.confidence;
  }
  if (t < warn_at_ns_) return;
  const double untracked_s = 1e-9 * static_cast<double>(t - *untracked_since_ns_);
  const TrackOptions& o = options_.track;
  const std::string what =
      fmt::format("{} for {:.1f} s at t={:.3f} s: ", to_string(step.state), untracked_s, 1e-9 * t);
  if (!best_.has_pose) {
    ctx.log().warn("{}no frame of the last {:.1f} s had a pose from PnP", what, options_.no_track_warn_s);
  } else if (best_confidence_ >= 1.0) {
    ctx.log().warn("{}confident frames, but not {} in a row within the innovation bounds of each other", what,
                   o.acquire_frames);
  } else {
    ctx.log().warn("{}the best frame of the last {:.1f} s had {} inliers (min {}) of {} pairs, ratio {:.3f} (min "
                   "{:.3f}), mask IoU {:.2f} (min {:.2f}): confidence {:.2f}",
                   what, options_.no_track_warn_s, best_.inliers, o.min_inliers, best_.correspondences,
                   static_cast<double>(best_.inliers) / std::max(best_.correspondences, 1), o.min_inlier_ratio,
                   best_.mask_iou, o.min_mask_iou, best_confidence_);
  }
  warn_at_ns_ = t + period_ns;
  best_confidence_ = -1.0;
}

Status TrackNode::close(Context& ctx) {
  if (!machine_) return Status::Ok();
  const TrackStats& s = machine_->stats();
  int64_t frames = 0;
  for (int k = 0; k < kNumTrackStates; ++k) {
    const std::string name = to_string(static_cast<TrackState>(k));
    ctx.record_metric("frames_" + name, static_cast<double>(s.frames[k]));
    ctx.record_metric(name + "_s", s.seconds[k]);
    frames += s.frames[k];
  }
  ctx.record_metric("acquisitions", static_cast<double>(s.acquisitions));
  ctx.record_metric("losses", static_cast<double>(s.losses));
  ctx.record_metric("gaps_bridged", static_cast<double>(s.gaps_bridged));
  ctx.record_metric("reacquisitions", static_cast<double>(s.reacquisition_s.size()));
  if (s.first_acquisition_s) ctx.record_metric("first_acquisition_s", *s.first_acquisition_s);
  if (!s.reacquisition_s.empty()) {
    double sum = 0.0;
    for (double r : s.reacquisition_s) sum += r;
    ctx.record_metric("reacquisition_s_mean", sum / static_cast<double>(s.reacquisition_s.size()));
    ctx.record_metric("reacquisition_s_max", *std::max_element(s.reacquisition_s.begin(), s.reacquisition_s.end()));
  }
  if (frames > 0) ctx.record_metric("confidence_mean", s.confidence_sum / static_cast<double>(frames));
  ctx.log().info("{} frames: {} searching, {} tracking, {} lost; {} tracks, {} losses, {} re-acquired, {} gaps bridged",
                 frames, s.frames[0], s.frames[1], s.frames[2], s.acquisitions, s.losses, s.reacquisition_s.size(),
                 s.gaps_bridged);
  return Status::Ok();
}

}  // namespace pushflow::track
