#pragma once
// start_region: a motion-capture-free start for the vision loop. Until the predictor has said anything, it predicts
// the box where a push starts: in contact, centred on the bumper (a pose fixed in the robot frame). After that it
// passes the predictor's poses on, each once at its own stamp, so the RoI never needs motion capture.
//
//   robot_pose (Pose T_W_R, EXACT: drives) ----------+--> start_region --> object_pose (Pose T_W_O)
//   prediction (Pose T_W_O, LATEST_BEFORE, optional) -+
//
// Example config:
//   node { name: "start" plugin: "start_region"
//          input { port: "robot_pose" from: "world.robot_pose" }
//          input { port: "prediction" from: "predictor.object_pose" back_edge: true } }

#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <vector>

namespace pushflow::start_region {

struct StartRegionOptions {
  std::vector<double> box_in_robot_m{0.66, 0.0, 0.1825};  // box centre in R at the start: x ahead, y left, z up, m
  double box_yaw_in_robot_rad = M_PI / 2;                  // box yaw relative to the robot at the start, rad
};

class StartRegionNode : public Node {
 public:
  StartRegionNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;

 private:
  StartRegionOptions options_;
  InputPort<msg::Pose> robot_, prediction_;
  OutputPort<msg::Pose> out_;
  Eigen::Isometry3d T_R_O_ = Eigen::Isometry3d::Identity();  // the start region in the robot frame (from open())
  int64_t last_out_ns_ = INT64_MIN;
};

}  // namespace pushflow::start_region
