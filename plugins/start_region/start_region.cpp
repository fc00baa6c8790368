// start_region: a motion-capture-free start for the vision loop. Until the predictor has said anything, it predicts
// the box where a push starts: in contact, centred on the bumper (a pose fixed in the robot frame). After that it
// passes the predictor's poses on, so the RoI never needs motion capture.
#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

namespace pushflow {

class StartRegion : public Node {
 public:
  StartRegion() {
    robot_ = declare_input<msg::Pose>("robot_pose", "T_W_R; drives the node");
    prediction_ = declare_input<msg::Pose>("prediction", "the predictor's T_W_O (wire LATEST_BEFORE)", false);
    out_ = declare_output<msg::Pose>("object_pose", "T_W_O: the start region until the first prediction, then each prediction");
    offset_ = declare_param<std::vector<double>>("box_in_robot_m", {0.66, 0.0, 0.1825},
                                                 "box centre in the robot frame at the start (x ahead, y left, z up), m",
                                                 {-10, 10});
    yaw_deg_ = declare_param<double>("box_yaw_in_robot_deg", 90.0, "box yaw relative to the robot at the start, deg",
                                     {-360, 360});
  }

  Status process(ProcessContext& ctx) override {
    const msg::Pose* prediction = ctx.input(prediction_);
    const auto stamp = ctx.input_stamp_ns(prediction_);
    if (prediction && stamp) {
      if (*stamp > last_out_ns_) {
        ctx.emit(out_, *prediction, *stamp);
        last_out_ns_ = *stamp;
      }
      return Status::Ok();
    }
    const Eigen::Isometry3d T_W_R = pose_from_msg(*ctx.input(robot_));
    const std::vector<double> o = ctx.param(offset_);
    PF_CHECK(o.size() == 3) << "parameter 'box_in_robot_m' needs 3 values (x, y, z), got " << o.size();
    const Eigen::Isometry3d T_R_O = Eigen::Translation3d(o[0], o[1], o[2]) *
                                    Eigen::AngleAxisd(ctx.param(yaw_deg_) * M_PI / 180.0, Eigen::Vector3d::UnitZ());
    const Eigen::Isometry3d T_W_O = T_W_R * T_R_O;
    ctx.emit(out_, pose_to_msg(T_W_O, ctx.stamp_ns(), "W", "O"));
    last_out_ns_ = ctx.stamp_ns();
    return Status::Ok();
  }

 private:
  InputPort<msg::Pose> robot_, prediction_;
  OutputPort<msg::Pose> out_;
  Param<std::vector<double>> offset_;
  Param<double> yaw_deg_;
  int64_t last_out_ns_ = INT64_MIN;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::StartRegion, "MoCap-free start: the box on the bumper until the first prediction")
