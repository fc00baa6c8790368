#include "bop_player_node.h"

#include <pushflow/pose_conversions.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include <cmath>

namespace pushflow::bop_player {
namespace {

// The frame's camera: K, and T_W_C from the dataset. The published "robot" is the camera itself (T_R_C = I).
msg::CameraInfo camera_info_of(const BopFrame& frame, int64_t stamp_ns) {
  msg::CameraInfo info = camera_info_to_msg(frame.width, frame.height, frame.fx, frame.fy, frame.cx, frame.cy,
                                            Eigen::Isometry3d::Identity(), stamp_ns);
  *info.mutable_t_w_c() = pose_to_msg(frame.T_W_C, stamp_ns, frames::kWorld, frames::kCamera);
  return info;
}

msg::Scalar scalar(double value) {
  msg::Scalar s;
  s.set_value(value);
  return s;
}

}  // namespace

BopPlayerNode::BopPlayerNode() {
  declare_source();
  image_ = declare_output<ImageFrame>("image", "the image, CV_8UC3 RGB; camera = camera_info, with T_W_C");
  camera_info_ = declare_output<msg::CameraInfo>("camera_info", "K from scene_camera.json cam_K; T_R_C = identity");
  robot_pose_ = declare_output<msg::Pose>("robot_pose", "T_W_C (W -> R, the camera is the robot), metres");
  object_pose_gt_ = declare_output<msg::Pose>("object_pose_gt", "T_W_O = T_W_C * T_C_O, ground truth");
  scene_id_ = declare_output<msg::Scalar>("scene_id", "BOP scene id of the frame");
  im_id_ = declare_output<msg::Scalar>("im_id", "BOP image id of the frame");
  BopSplitOptions& dataset = options_.dataset;
  bind_required_param("dataset_dir", &dataset.dataset_dir, "BOP dataset folder (holds camera.json)");
  bind_param("split", &dataset.split, "split folder to play (test, train, ...)");
  bind_param("scenes", &options_.scenes, "scene ids to play; empty = every scene", {0, 1e6});
  bind_param("obj_id", &dataset.obj_id, "object whose instance each frame carries", {1, 1e6});
  bind_param("max_images", &dataset.max_images, "images to play at most; 0 = all", {0, 1e9});
  bind_param("min_visib_fract", &dataset.min_visib_fract,
             "instances less visible are skipped (scene_gt_info.json); 0 = no filter", {0, 1});
  bind_param("rate_hz", &options_.rate_hz, "frame rate of the synthetic stamps, Hz", {1e-3, 1e9});
  bind_param("stop_at_end", &options_.stop_at_end, "ask the graph to stop after the last image");
}

Status BopPlayerNode::open(Context& ctx) {
  BopSplitOptions options = options_.dataset;
  PF_CHECK(!options.dataset_dir.empty()) << "parameter 'dataset_dir' is empty";
  PF_CHECK(!options.split.empty()) << "parameter 'split' is empty";
  for (double s : options_.scenes) {
    PF_CHECK(s == std::floor(s)) << "parameter 'scenes': " << s << " is not a scene id";
    options.scenes.push_back(static_cast<int>(s));
  }
  BopSplitCounts counts;
  PF_RETURN_IF_ERROR(load_bop_split(options, &frames_, &counts));
  period_ns_ = std::max<int64_t>(1, std::llround(1e9 / options_.rate_hz));
  ctx.log().info("playing {} image(s) of object {} from {} scene(s) of '{}/{}' ({} below min_visib_fract {}, {} "
                 "further instance(s) of the object left out)",
                 frames_.size(), options.obj_id, counts.scenes, options.dataset_dir, options.split,
                 counts.skipped_visibility, options.min_visib_fract, counts.extra_instances);
  return Status::Ok();
}

Status BopPlayerNode::process(ProcessContext& ctx) {
  if (next_ >= frames_.size()) return Status::Ok();
  const BopFrame& frame = frames_[next_];
  const int64_t t = ctx.stamp_ns();
  ++next_;
  if (next_ < frames_.size()) {
    ctx.schedule_tick(static_cast<int64_t>(next_) * period_ns_);
  } else if (options_.stop_at_end) {
    ctx.request_stop("bop_player: split '" + options_.dataset.split + "' done (" + std::to_string(frames_.size()) +
                     " images)");
  }

  const cv::Mat bgr = cv::imread(frame.rgb_path, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    ++unreadable_;
    return StatusBuilder() << "'" << frame.rgb_path << "' is not a readable image; frame skipped";
  }
  if (bgr.cols != frame.width || bgr.rows != frame.height) {
    ++unreadable_;
    return StatusBuilder() << "'" << frame.rgb_path << "' is " << bgr.cols << " x " << bgr.rows
                           << " px, camera.json says " << frame.width << " x " << frame.height << "; frame skipped";
  }
  ImageFrame image;
  cv::cvtColor(bgr, image.pixels, cv::COLOR_BGR2RGB);
  image.camera = camera_info_of(frame, t);
  ctx.emit(camera_info_, image.camera, t);
  ctx.emit(image_, std::move(image), t);
  ctx.emit(robot_pose_, pose_to_msg(frame.T_W_C, t, frames::kWorld, frames::kRobot), t);
  ctx.emit(object_pose_gt_, pose_to_msg(frame.T_W_C * frame.T_C_O, t, frames::kWorld, frames::kObject), t);
  ctx.emit(scene_id_, scalar(frame.scene_id), t);
  ctx.emit(im_id_, scalar(frame.im_id), t);
  ++played_;
  return Status::Ok();
}

Status BopPlayerNode::close(Context& ctx) {
  ctx.log().info("played {} of {} image(s), {} unreadable", played_, frames_.size(), unreadable_);
  ctx.record_metric("images_played", static_cast<double>(played_));
  return Status::Ok();
}

}  // namespace pushflow::bop_player
