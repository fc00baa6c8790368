#include "predictor_node.h"

#include "object_pose_prediction.h"

#include <pushflow/assets.h>
#include <pnn/model_file.h>

#include <cmath>

namespace pushflow::predictor {

PredictorNode::PredictorNode() {
  state_in_ = declare_input<msg::PushState>("state", "11-D pushing state (W) the prediction starts from",
                                            InputWiring::latest_before());
  cmd_in_ = declare_input<msg::Control>("cmd_vel", "u_opt, the command applied during the next step; drives the node");
  estimate_in_ = declare_input<msg::Pose>("estimate", "last estimated T_W_O: its z, roll and pitch are kept",
                                          InputWiring::latest_before().optional());
  pose_out_ = declare_output<msg::Pose>("object_pose", "predicted T_W_O, stamped with the time it is valid at");
  bind_param("model", &options_.model, "object dynamics model file (.pnn), the one mppi uses");
  bind_param("dt_s", &options_.dt_s, "prediction step; must match the model's training step", {0.01, 1.0});
  bind_param("z_m", &options_.z_m, "height of the box centre while no estimate has arrived (default: the default box)",
             {-10, 10});
}

Status PredictorNode::open(Context& ctx) {
  // One prediction is one model step: dt_s must be the step the model was trained at.
  std::string model_path;
  PF_RETURN_IF_ERROR(pnn::load_model_for_step(options_.model, options_.dt_s, &model_data_, &model_path));
  if (model_data_.step_s == 0)
    ctx.log().warn("the model {} does not record its training step (a version 1 file): dt_s = {} s is not checked",
                   model_path, options_.dt_s);
  dt_ns_ = static_cast<int64_t>(std::llround(options_.dt_s * 1e9));
  return Status::Ok();
}

Status PredictorNode::process(ProcessContext& ctx) {
  const msg::PushState& state_msg = *ctx.input(state_in_);
  const msg::Control& cmd = *ctx.input(cmd_in_);
  if (!state_msg.ready()) return Status::Ok();  // nothing trustworthy to predict from yet
  Eigen::Matrix<float, pnn::kStateDim, 1> state;
  Status accepted = pnn::state_from_msg(state_msg, limits_, &state);
  if (!accepted.ok()) return accepted.prepend("no prediction: ");
  PF_CHECK(std::isfinite(cmd.v()) && std::isfinite(cmd.w()))
      << "no prediction: cmd_vel is not finite (" << cmd.v() << ", " << cmd.w() << ")";

  const auto next = predict_object(model_data_, state, Eigen::Vector2f(cmd.v(), cmd.w()));
  Eigen::Isometry3d T_W_O_estimate = Eigen::Isometry3d::Identity();
  T_W_O_estimate.translation().z() = options_.z_m;
  if (const msg::Pose* estimate = ctx.input(estimate_in_)) {
    Eigen::Isometry3d T;  // a malformed estimate leaves the default height and no tilt
    if (pose_from_msg(*estimate, "estimate", &T).ok()) {
      T_W_O_estimate.linear() = T.linear();
      T_W_O_estimate.translation().z() = T.translation().z();
    }
  }
  const Eigen::Isometry3d T_W_O =
      lift_to_pose(next(pnn::kX), next(pnn::kY), next(pnn::kTheta), T_W_O_estimate);

  const int64_t valid_at_ns = ctx.stamp_ns() + dt_ns_;
  ctx.emit(pose_out_, pose_to_msg(T_W_O, valid_at_ns, frames::kWorld, frames::kObject), valid_at_ns);
  return Status::Ok();
}

}  // namespace pushflow::predictor
