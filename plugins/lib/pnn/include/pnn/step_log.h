#pragma once
// Step logs: the CSV the dataset graph (and pushflow-collect-pushes) writes, one row per control step:
//
//   episode,t_s,rx,ry,rtheta,rv,rw,ox,oy,otheta,ovx,ovy,oomega,u_v,u_w
//
// robot and object state at t_s (W frame; object velocities in W) and the command applied during [t_s, t_s + dt).
// Reading splits the rows into trajectories: runs of one episode whose consecutive stamps are dt apart.

#include "pnn/push_features.h"

#include <pushflow/status.h>

#include <fstream>
#include <string>
#include <vector>

namespace pushflow::pnn {

inline constexpr const char* kStepLogHeader = "episode,t_s,rx,ry,rtheta,rv,rw,ox,oy,otheta,ovx,ovy,oomega,u_v,u_w";

// One uninterrupted run of control steps.
struct Trajectory {
  std::string episode;  // "<file>:<episode>"
  std::vector<double> t_s;
  StateBatch states;      // 11 x T
  ControlBatch controls;  // 2 x T, controls.col(t) applied during [t_s[t], t_s[t+1])
  int steps() const { return static_cast<int>(t_s.size()); }
};

// Reads step-log files and appends their trajectories. A row whose stamp is not dt_s (+-25%) after the previous row of
// its episode starts a new trajectory; trajectories shorter than two rows are dropped. Malformed rows are errors that
// name the file and line.
Status read_step_logs(const std::vector<std::string>& paths, double dt_s, std::vector<Trajectory>* trajectories);

// One-step transitions of a set of trajectories, as batches (one column per transition).
struct Transitions {
  StateBatch states;
  ControlBatch controls;
  StateBatch next_states;
  Eigen::Index size() const { return states.cols(); }
};
Transitions transitions_of(const std::vector<Trajectory>& trajectories);

// Writes step-log rows (used by the data collector and by tests).
class StepLogWriter {
 public:
  Status open(const std::string& path);
  // state: 11 values in PushState order; control: v, w.
  void write(const std::string& episode, double t_s, const Eigen::Matrix<float, kStateDim, 1>& state, float u_v,
             float u_w);
  Status close();

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace pushflow::pnn
