// pose_switch: the thesis' "running start". Passes the motion-capture pose stream for the first start_s seconds,
// then the vision pose stream, so a camera loop can start before it has a prediction of its own.
#include <pushflow/pushflow.h>

namespace pushflow {

class PoseSwitch : public Node {
 public:
  PoseSwitch() {
    mocap_ = declare_input<msg::Pose>("mocap", "motion-capture T_W_O; drives the node");
    vision_ = declare_input<msg::Pose>("vision", "T_W_O from the pose estimator (wire LATEST_BEFORE)", false);
    out_ = declare_output<msg::Pose>("object_pose", "mocap until start_s, then each new vision pose");
    start_s_ = declare_param<double>("start_s", 1.0, "graph time during which the mocap stream is passed, s", {0, 1e6});
  }

  Status process(ProcessContext& ctx) override {
    const int64_t switch_ns = static_cast<int64_t>(ctx.param(start_s_) * 1e9);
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

 private:
  InputPort<msg::Pose> mocap_, vision_;
  OutputPort<msg::Pose> out_;
  Param<double> start_s_;
  int64_t last_out_ns_ = INT64_MIN;
  bool switched_ = false;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::PoseSwitch, "Running start: motion capture first, then the vision poses")
