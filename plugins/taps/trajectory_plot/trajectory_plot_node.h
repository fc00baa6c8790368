#pragma once
// trajectory_plot: a sink that draws the push seen from above (robot and box paths, box outlines, the goal) into a
// PNG at close, and saves every n-th camera frame, so a run leaves pictures a person can look at.
//
//   robot_pose (Pose T_W_R, EXACT: drives) --------+
//   object_pose (Pose T_W_O, LATEST_BEFORE) --------+--> trajectory_plot --> OUT_DIR/trajectory.png, OUT_DIR/frames/
//   image (ImageFrame, LATEST_BEFORE, optional) ----+                       OUT_DIR/trajectory.csv (csv: true)
//
// Example config:
//   node { name: "plot" plugin: "trajectory_plot" param { key: "out_dir" value: "demo_output" }
//          input { port: "robot_pose" from: "world.robot_pose" }
//          input { port: "object_pose" from: "world.object_pose_gt" }
//          input { port: "image" from: "world.image" } }

#include <Eigen/Core>
#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::trajectory_plot {

struct TrajectoryPlotOptions {
  std::string out_dir = "pushflow_output";    // folder for trajectory.png and frames/ (created)
  Eigen::Vector2d goal{5.0, 0.0};             // goal of the box in W: x, y, m
  double success_radius_m = 1.0;              // circle drawn around the goal, m
  std::string model = "obj_000001.ply";       // object model whose footprint is drawn (path or shared asset)
  double model_metres_per_unit = 0.001;       // the model's unit (BOP models are in millimetres)
  int64_t save_every_n_images = 5;            // save one camera frame in n; 0 = none
  double sample_period_s = 0.1;               // path sample spacing, s
  bool csv = false;                           // also write the sampled paths to OUT_DIR/trajectory.csv
};

class TrajectoryPlotNode : public Node {
 public:
  TrajectoryPlotNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  TrajectoryPlotOptions options_;
  InputPort<msg::Pose> robot_, object_;
  InputPort<ImageFrame> image_;
  Eigen::Vector2d box_size_m_ = Eigen::Vector2d::Zero();  // the model's footprint along x_O, y_O, m
  std::vector<PlanarPose> robot_path_, object_path_;
  std::vector<int64_t> sample_ns_;  // stamp of each path sample
  int64_t last_sample_ns_ = 0;
  int64_t images_seen_ = 0;
  int frames_written_ = 0;
};

}  // namespace pushflow::trajectory_plot
