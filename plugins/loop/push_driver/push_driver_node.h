#pragma once
// push_driver: randomized in-contact pushes for data collection (see push_policy.h and README.md).
//
//   world.robot_state, world.object_state_gt (EXACT, 120 Hz) --> push_driver --> cmd_vel (10 Hz) --> world (back edge)
//   world.episode (LATEST_BEFORE, optional) ------------------^        \--> step log CSV (one row per command)
//
// It fires on every state sample and commands at control_period_s, so each command is computed from, and logged
// with, the state at exactly its own timestamp. Each row of the step log holds that state and the command applied
// during [t_s, t_s + control_period_s), the format the object dynamics trainer reads.
//
// Example config:
//   node {
//     name: "driver" plugin: "push_driver"
//     param { key: "step_log" value: "./dataset/step_log.csv" }
//     input { port: "robot_state" from: "world.robot_state" }
//     input { port: "object_state" from: "world.object_state_gt" }
//     input { port: "episode" from: "world.episode" }
//   }

#include "push_policy.h"

#include <pnn/step_log.h>
#include <pushflow/pushflow.h>

#include <cstdint>
#include <optional>
#include <string>

namespace pushflow::push_driver {

// The node's settings: the policy's options (parameters bound to the fields of the same name, see push_policy.h),
// the command period and the step log.
struct PushDriverOptions {
  PushPolicyOptions policy;
  double control_period_s = 0.1;  // time between commands, s
  std::string step_log;           // step-log CSV to write; empty: none
  bool overwrite = false;         // replace an existing step log
};

class PushDriverNode : public Node {
 public:
  PushDriverNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  Status open_step_log();
  // A START newer than the current episode's begins the next one: fresh segment, new episode in the step log.
  void update_episode(ProcessContext& ctx);

  PushDriverOptions options_;
  InputPort<msg::RobotState> robot_state_;
  InputPort<msg::ObjectState> object_state_;
  InputPort<msg::EpisodeEvent> episode_;
  OutputPort<msg::Control> cmd_vel_;

  std::optional<PushPolicy> policy_;
  int64_t period_ns_ = 0;
  std::optional<int64_t> next_command_ns_;
  std::optional<int64_t> episode_start_ns_;
  int episode_index_ = 0;
  int64_t commands_ = 0, reacquiring_ = 0;
  std::string step_log_path_;
  bool logging_ = false;  // the step log is open
  pnn::StepLogWriter step_log_writer_;
};

}  // namespace pushflow::push_driver
