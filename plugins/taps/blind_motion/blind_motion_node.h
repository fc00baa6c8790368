#pragma once
// blind_motion: watches that the robot never drives blind. It compares the robot's own motion (the world's robot
// state, the truth) with the age of the latest valid (ready) estimate the controller could have acted on, and
// records, at close, the longest time the robot was still moving after its last valid estimate.
//
//   robot_state (RobotState, EXACT: drives) ---->+--------------+
//   estimate (PushState, LATEST_BEFORE) -------->| blind_motion |--> run metrics at close:
//                                                +--------------+    blind_motion_max_s, estimate_gap_max_s,
//                                                                    moving_samples
//
// blind_motion_max_s: over every sample where the robot moves (|v| > moving_speed_mps or |w| > moving_rate_radps),
// the largest time since the last ready estimate (since the first sample, before any). A loop that stops when its
// estimate is lost keeps this at most the world's command timeout plus the time the robot takes to brake.
// estimate_gap_max_s: the longest time between ready estimates (whether the robot moved or not), up to the last
// sample; it says whether the estimate was lost at all.
//
// Example config (graphs/soak_mocap.pbtxt):
//   node { name: "blind" plugin: "blind_motion"
//          input { port: "robot_state" from: "world.robot_state" }
//          input { port: "estimate" from: "estimator.state" } }

#include <pushflow/pushflow.h>

#include <cstdint>
#include <optional>

namespace pushflow::blind_motion {

class BlindMotionNode : public Node {
 public:
  struct Options {
    double moving_speed_mps = 0.01;   // the robot moves when |v| exceeds this
    double moving_rate_radps = 0.02;  // ... or |w| exceeds this
  };

  BlindMotionNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  Options options_;
  InputPort<msg::RobotState> robot_state_;
  InputPort<msg::PushState> estimate_;

  std::optional<int64_t> first_sample_ns_, last_valid_ns_, last_sample_ns_;
  int64_t blind_motion_max_ns_ = 0, gap_max_ns_ = 0, moving_samples_ = 0;
};

}  // namespace pushflow::blind_motion
