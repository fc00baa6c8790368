#include "pose_switch_node.h"

namespace pushflow::pose_switch {

PoseSwitchNode::PoseSwitchNode() {
  mocap_ = declare_input<msg::Pose>("mocap", "motion-capture T_W_O; drives the node");
  vision_ = declare_input<msg::Pose>("vision", "T_W_O from the pose estimator (absent until the first pose)",
                                     InputWiring::latest_before().optional());
  out_ = declare_output<msg::Pose>("object_pose", "mocap until start_s, then each new vision pose");
  bind_param("start_s", &options_.start_s, "graph time during which the mocap stream is passed, s", {0, 1e6});
}

Status PoseSwitchNode::process(ProcessContext& ctx) {
  const int64_t switch_ns = static_cast<int64_t>(options_.start_s * 1e9);
  if (ctx.stamp_ns() < switch_ns) {
    ctx.emit(out_, *ctx.input(mocap_));
    last_out_ns_ = ctx.stamp_ns();
    return Status::Ok();
  }
  if (!switched_) {
    ctx.log().info("running start over at {:.2f} s: following the vision poses", ctx.stamp_ns() * 1e-9);
    switched_ = true;
  }
  const msg::Pose* vision = ctx.input(vision_);
  const auto stamp = ctx.input_stamp_ns(vision_);
  if (vision && stamp && *stamp > last_out_ns_) {
    ctx.emit(out_, *vision, *stamp);
    last_out_ns_ = *stamp;
  }
  return Status::Ok();
}

}  // namespace pushflow::pose_switch
