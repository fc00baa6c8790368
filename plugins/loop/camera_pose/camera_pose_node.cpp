#include "camera_pose_node.h"

namespace pushflow::camera_pose {

CameraPoseNode::CameraPoseNode() {
  image_in_ = declare_input<ImageFrame>("image", "camera frame with K and T_R_C; drives the node");
  robot_pose_ = declare_input<msg::Pose>("robot_pose", "T_W_R, interpolated at the frame's time",
                                         InputWiring::latest_before().interpolated());
  image_out_ = declare_output<ImageFrame>("image", "the same frame with T_W_C = T_W_R T_R_C at its time");
}

Status CameraPoseNode::process(ProcessContext& ctx) {
  ++frames_;
  ImageFrame frame = *ctx.input(image_in_);  // shares the pixels
  frame.camera.clear_t_w_c();
  Eigen::Isometry3d T_W_R;
  Status status = pose_from_msg(*ctx.input(robot_pose_), "robot_pose", &T_W_R);
  if (status.ok()) status = stamp_camera_pose(T_W_R, ctx.stamp_ns(), &frame.camera);
  if (!status.ok()) ++unposed_;
  ctx.emit(image_out_, std::move(frame));
  return status.prepend("frame at " + std::to_string(ctx.stamp_ns()) + " ns goes on without T_W_C: ");
}

Status CameraPoseNode::close(Context& ctx) {
  ctx.record_metric("frames_without_camera_pose", static_cast<double>(unposed_));
  ctx.log().info("{} frames, {} without a camera pose", frames_, unposed_);
  return Status::Ok();
}

}  // namespace pushflow::camera_pose
