// predictor: where the box will be one step from now (thesis eq. 1-2). Re-feeds the controller's command u_opt
// through the dynamics ensemble from the current state and emits the predicted T_W_O, stamped with the time it is
// valid at (state stamp + dt_s), for the RoI stage to wait for.
//
//   state (PushState, EXACT) ----+
//   cmd_vel (Control, EXACT) ----+--> predictor --> object_pose (Pose T_W_O at t + dt)
//   estimate (Pose, optional) ---+    z, roll and pitch of the last estimated pose
//
// Example graph snippet:
//   node { name: "predictor" plugin: "predictor"
//          input { port: "state" from: "estimator.state" }
//          input { port: "cmd_vel" from: "mppi.cmd_vel" }
//          input { port: "estimate" from: "pnp.object_pose" policy: LATEST_BEFORE } }

#include "object_pose_prediction.h"

#include <pushflow/pnn/model_file.h>
#include <pushflow/pnn/push_state_msg.h>
#include <pushflow/pushflow.h>

#include <cmath>

#ifndef PUSHFLOW_MPPI_ASSETS
#error "PUSHFLOW_MPPI_ASSETS must name the mppi plugin's assets folder (the shared model file)"
#endif

namespace pushflow {
namespace {

class PredictorNode : public Node {
 public:
  PredictorNode() {
    state_in_ = declare_input<msg::PushState>("state", "11-D pushing state (W) the prediction starts from");
    cmd_in_ = declare_input<msg::Control>("cmd_vel", "u_opt, the command applied during the next step");
    estimate_in_ = declare_input<msg::Pose>("estimate", "last estimated T_W_O: its z, roll and pitch are kept", false);
    pose_out_ = declare_output<msg::Pose>("object_pose", "predicted T_W_O, stamped with the time it is valid at");
    model_ = declare_param<std::string>("model", PUSHFLOW_MPPI_ASSETS "/pnn_box.pnn",
                                        "object dynamics model file (.pnn), the one mppi uses");
    dt_ = declare_param<double>("dt_s", 0.1, "prediction step; must match the model's training step", {0.01, 1.0});
    z_ = declare_param<double>("z_m", 0.1825,
                               "height of the box centre while no estimate has arrived (default: the default box)",
                               {-10, 10});
  }

  Status open(Context& ctx) override {
    PF_RETURN_IF_ERROR(pnn::load_model(ctx.param(model_), &model_data_));
    dt_ns_ = static_cast<int64_t>(std::llround(ctx.param(dt_) * 1e9));
    return Status::Ok();
  }

  Status process(ProcessContext& ctx) override {
    const msg::PushState& state_msg = *ctx.input(state_in_);
    const msg::Control& cmd = *ctx.input(cmd_in_);
    if (!state_msg.ready()) return Status::Ok();  // nothing trustworthy to predict from yet
    Eigen::Matrix<float, pnn::kStateDim, 1> state;
    Status accepted = pnn::state_from_msg(state_msg, limits_, &state);
    if (!accepted.ok()) return accepted.prepend("no prediction: ");
    PF_CHECK(std::isfinite(cmd.v()) && std::isfinite(cmd.w()))
        << "no prediction: cmd_vel is not finite (" << cmd.v() << ", " << cmd.w() << ")";

    const auto next = predictor::predict_object(model_data_, state, Eigen::Vector2f(cmd.v(), cmd.w()));
    Eigen::Isometry3d T_W_O_estimate = Eigen::Isometry3d::Identity();
    T_W_O_estimate.translation().z() = ctx.param(z_);
    if (const msg::Pose* estimate = ctx.input(estimate_in_)) {
      Eigen::Isometry3d T;  // a malformed estimate leaves the default height and no tilt
      if (pose_from_msg(*estimate, "estimate", &T).ok()) {
        T_W_O_estimate.linear() = T.linear();
        T_W_O_estimate.translation().z() = T.translation().z();
      }
    }
    const Eigen::Isometry3d T_W_O =
        predictor::lift_to_pose(next(pnn::kX), next(pnn::kY), next(pnn::kTheta), T_W_O_estimate);

    const int64_t valid_at_ns = ctx.stamp_ns() + dt_ns_;
    ctx.emit(pose_out_, pose_to_msg(T_W_O, valid_at_ns, "W", "O"), valid_at_ns);
    return Status::Ok();
  }

 private:
  InputPort<msg::PushState> state_in_;
  InputPort<msg::Control> cmd_in_;
  InputPort<msg::Pose> estimate_in_;
  OutputPort<msg::Pose> pose_out_;
  Param<std::string> model_;
  Param<double> dt_, z_;

  pnn::Ensemble model_data_;
  pnn::StateLimits limits_;
  int64_t dt_ns_ = 0;
};

}  // namespace
}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::PredictorNode, "Predicts the box pose one control step ahead with the dynamics ensemble")
