#include "render_gt_node.h"

#include <pushflow/pose_conversions.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>

namespace pushflow::render_gt {

RenderGtNode::RenderGtNode() {
  image_ = declare_input<ImageFrame>("image", "the recorded frame: its stamp and its camera (K, size, T_R_C); drives");
  robot_pose_ = declare_input<msg::Pose>("robot_pose", "T_W_R at the frame's time (motion capture)",
                                         InputWiring::latest_before().interpolated());
  object_pose_ = declare_input<msg::Pose>("object_pose", "T_W_O at the frame's time (motion capture, model frame)",
                                          InputWiring::latest_before().interpolated());
  depth_ = declare_output<ImageFrame>("depth", "CV_32FC1 metres along z_C (box, robot body, floor), 0 = no hit");
  mask_ = declare_output<ImageFrame>("mask", "CV_8UC1, 255 where the box is visible");

  bind_param("assets_dir", &options_.assets_dir,
             "folder with the box model obj_000001.ply and its box_texture.png; empty = the shared assets");
  bind_param("robot_length_m", &options_.robot_length_m, "the robot's body along x_R, bumper included, m", {0.21, 10});
  bind_param("robot_width_m", &options_.robot_width_m, "the robot's body along y_R (the bumper's width), m",
             {0.31, 10});
  bind_param("occluder_mask", &options_.occluder_mask,
             "PNG of the image's size whose nonzero pixels hide the box (parts of the robot its model lacks); "
             "empty = none");
  bind_param("max_pose_age_s", &options_.max_pose_age_s,
             "a frame whose robot or object pose is older than this is not rendered, s", {0, 10});
}

Status RenderGtNode::open(Context&) {
  occluder_.release();
  if (!options_.occluder_mask.empty()) {
    occluder_ = cv::imread(options_.occluder_mask, cv::IMREAD_GRAYSCALE);
    PF_CHECK(!occluder_.empty()) << "parameter 'occluder_mask': cannot read '" << options_.occluder_mask
                                 << "' as an image";
  }
  world_.reset();
  renderer_.reset();
  rendered_ = stale_ = 0;
  return Status::Ok();
}

Status RenderGtNode::prepare(const msg::CameraInfo& camera, Context& ctx) {
  msg::CameraInfo key = camera;  // the camera without its stamps, which change every frame
  key.clear_header();
  key.clear_t_w_c();
  key.mutable_t_r_c()->clear_header();
  if (world_ && key.SerializeAsString() == world_camera_.SerializeAsString()) return Status::Ok();

  Eigen::Isometry3d T_R_C;
  PF_RETURN_IF_ERROR(pose_from_msg(camera.t_r_c(), "input 'image': camera T_R_C", &T_R_C));
  sim::PushWorldConfig config;
  config.assets_dir = options_.assets_dir;
  config.robot.length_m = options_.robot_length_m;
  config.robot.width_m = options_.robot_width_m;
  config.camera.width_px = static_cast<int>(camera.width());
  config.camera.height_px = static_cast<int>(camera.height());
  config.camera.fx_px = camera.fx();
  config.camera.fy_px = camera.fy();
  config.camera.cx_px = camera.cx();
  config.camera.cy_px = camera.cy();
  config.camera.set_mount(T_R_C);
  PF_RETURN_IF_ERROR(
      config.validate().prepend("the scene for the frames (its camera is the frames', its robot the parameters): "));
  if (world_) ctx.log().warn("the frames' camera changed: rebuilding the scene");
  renderer_.reset();
  PF_RETURN_IF_ERROR(sim::PushWorld::create(config, &world_));
  PF_RETURN_IF_ERROR(sim::CameraRenderer::create(*world_, &renderer_));
  world_->teleport(sim::RobotPlanarState(), world_->T_W_O());
  T_W_R_scene_ = world_->T_W_R();  // the robot at the scene's origin
  world_camera_ = key;
  return Status::Ok();
}

Status RenderGtNode::process(ProcessContext& ctx) {
  const ImageFrame& image = *ctx.input(image_);
  const int64_t stamp = ctx.stamp_ns();
  const int64_t max_age_ns = std::llround(options_.max_pose_age_s * 1e9);
  if (stamp - *ctx.input_stamp_ns(robot_pose_) > max_age_ns || stamp - *ctx.input_stamp_ns(object_pose_) > max_age_ns) {
    if (stale_++ == 0)
      ctx.log().warn("frame at {} ns: no motion-capture pose within {} s before it; such frames are not rendered",
                     stamp, options_.max_pose_age_s);
    return Status::Ok();
  }
  PF_RETURN_IF_ERROR(prepare(image.camera, ctx));
  PF_CHECK(occluder_.empty() || (occluder_.cols == image.pixels.cols && occluder_.rows == image.pixels.rows))
      << "parameter 'occluder_mask': '" << options_.occluder_mask << "' is " << occluder_.cols << "x" << occluder_.rows
      << ", the frames are " << image.pixels.cols << "x" << image.pixels.rows;

  Eigen::Isometry3d T_W_R, T_W_O;
  PF_RETURN_IF_ERROR(pose_from_msg(*ctx.input(robot_pose_), "input 'robot_pose'", &T_W_R));
  PF_RETURN_IF_ERROR(pose_from_msg(*ctx.input(object_pose_), "input 'object_pose'", &T_W_O));
  // The robot at the scene's origin, the box where the recording saw it from the robot.
  world_->teleport(sim::RobotPlanarState(), T_W_R_scene_ * T_W_R.inverse() * T_W_O);
  sim::RenderRequest request;
  request.rgb = false;
  request.depth = true;
  request.mask = true;
  sim::RenderedFrame frame;
  PF_RETURN_IF_ERROR(renderer_->render(*world_, request, &frame));
  if (!occluder_.empty()) frame.mask.setTo(0, occluder_);
  ++rendered_;
  ctx.emit(depth_, ImageFrame{frame.depth, image.camera});
  ctx.emit(mask_, ImageFrame{frame.mask, image.camera});
  return Status::Ok();
}

Status RenderGtNode::close(Context& ctx) {
  ctx.log().info("rendered {} frames; {} without a motion-capture pose near them", rendered_, stale_);
  ctx.record_metric("frames_rendered", static_cast<double>(rendered_));
  ctx.record_metric("frames_without_pose", static_cast<double>(stale_));
  renderer_.reset();
  world_.reset();
  return Status::Ok();
}

}  // namespace pushflow::render_gt
