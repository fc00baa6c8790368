#pragma once
// predictor: where the box will be one step from now (thesis eq. 1-2). Re-feeds the controller's command u_opt
// through the dynamics ensemble from the current state and emits the predicted T_W_O, stamped with the time it is
// valid at (state stamp + dt_s), for the RoI stage to project into the image taken then.
//
//   cmd_vel (Control, EXACT) --------+
//   state (PushState, LATEST_BEFORE) -+--> predictor --> object_pose (Pose T_W_O at t + dt)
//   estimate (Pose, LATEST_BEFORE) --+    optional: z, roll and pitch of the last estimated pose
//
// Example graph snippet:
//   node { name: "predictor" plugin: "predictor"
//          input { port: "cmd_vel" from: "mppi.cmd_vel" }
//          input { port: "state" from: "estimator.state" }
//          input { port: "estimate" from: "pnp.object_pose" } }

#include <pnn/ensemble.h>
#include <pnn/push_state_msg.h>
#include <pushflow/pushflow.h>

#include <cstdint>
#include <string>

namespace pushflow::predictor {

struct PredictorOptions {
  std::string model = "pnn_box.pnn";  // object dynamics model file (.pnn), the one mppi uses (pushflow/assets.h)
  double dt_s = 0.1;    // prediction step, s; must match the model's training step
  double z_m = 0.1825;  // height of the box centre while no estimate has arrived, m (the default box)
};

class PredictorNode : public Node {
 public:
  PredictorNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;

 private:
  PredictorOptions options_;
  InputPort<msg::PushState> state_in_;
  InputPort<msg::Control> cmd_in_;
  InputPort<msg::Pose> estimate_in_;
  OutputPort<msg::Pose> pose_out_;

  pnn::Ensemble model_data_;
  pnn::StateLimits limits_;
  int64_t dt_ns_ = 0;
};

}  // namespace pushflow::predictor
