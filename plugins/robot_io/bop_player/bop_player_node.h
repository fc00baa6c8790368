#pragma once
// bop_player: plays one split of a BOP dataset into a graph, one image per tick, with the ports of sim_world that a
// recorded dataset can fill, so the vision stages run offline on a dataset as they run on the simulator.
//
//   [ bop_player ] --> image (ImageFrame), camera_info (CameraInfo)             one of each per image,
//                  --> robot_pose (T_W_C), object_pose_gt (T_W_O)               all with the frame's stamp
//                  --> scene_id, im_id (Scalar): which BOP image the frame is
//
// The camera is the "robot": robot_pose is the camera pose T_W_C and every CameraInfo has T_R_C = identity; each
// frame's camera also carries T_W_C itself, as a frame from sim_world does. Frame k is stamped k / rate_hz on the graph clock; on the
// SIM clock the executor runs each frame through the graph before it ticks the next, so the dataset plays as fast
// as the graph allows. After the last image the stream ends and (stop_at_end) the graph is asked to stop.
// open() reads every JSON file and checks every image file exists (load_bop_split), so a broken dataset fails before
// the run with the file named; an image that exists but does not decode is an error of that frame only.
//
// Example config:
//   node {
//     name: "player" plugin: "bop_player"
//     param { key: "dataset_dir" value: "./dataset" }
//     param { key: "split" value: "test" }
//   }

#include "bop_split.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <vector>

namespace pushflow::bop_player {

class BopPlayerNode : public Node {
 public:
  struct Options {
    BopSplitOptions dataset;     // dataset_dir (required), split, obj_id, min_visib_fract, max_images
    std::vector<double> scenes;  // scene ids to play; empty: every scene
    double rate_hz = 30.0;       // frame rate of the synthetic stamps, Hz
    bool stop_at_end = true;     // ask the graph to stop after the last image
  };

  BopPlayerNode();
  const Options& options() const { return options_; }
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  OutputPort<ImageFrame> image_;
  OutputPort<msg::CameraInfo> camera_info_;
  OutputPort<msg::Pose> robot_pose_, object_pose_gt_;
  OutputPort<msg::Scalar> scene_id_, im_id_;
  Options options_;

  std::vector<BopFrame> frames_;
  int64_t period_ns_ = 0;
  size_t next_ = 0;
  int64_t played_ = 0, unreadable_ = 0;
};

}  // namespace pushflow::bop_player
