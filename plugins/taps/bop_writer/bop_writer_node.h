#pragma once
// bop_writer: a sink that turns rendered frames and ground-truth poses into a BOP dataset (see README.md).
//
//   image, depth, mask (one render) -----+
//   object_pose_gt, robot_pose -----------+--> bop_writer --> <output_dir>/ (BOP dataset)
//   robot_state, episode (optional) ------+
//
// Per frame: skip if the robot barely moved since the last written frame; annotate (full silhouette, GT info);
// pick the split (80/20 per manoeuvre); skip if too little of the box is visible for that split; write. Stops the
// graph once num_images are written.
//
// Example config:
//   node {
//     name: "bop" plugin: "bop_writer"
//     param { key: "num_images" value: "200" }
//     input { port: "image" from: "world.image" }
//     input { port: "depth" from: "world.depth" }
//     input { port: "mask" from: "world.mask" }
//     input { port: "object_pose_gt" from: "world.object_pose_gt" }
//     input { port: "robot_pose" from: "world.robot_pose" }
//     input { port: "robot_state" from: "world.robot_state" }
//     input { port: "episode" from: "world.episode" }
//   }

#include "bop_dataset_writer.h"
#include "frame_selector.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace pushflow::bop {

class BopWriterNode : public Node {
 public:
  struct Options {
    int64_t num_images = 200;            // images to write (train + test); then the graph stops
    BopDatasetOptions dataset;           // output_dir, model_ply, obj_id, depth_scale, overwrite
    FrameSelectorOptions selection;      // frame skipping and the train/test split
  };

  BopWriterNode();
  const Options& options() const { return options_; }
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // A START event newer than the one that began the current scene begins the next scene.
  void update_scene(ProcessContext& ctx);

  Options options_;
  InputPort<ImageFrame> image_, depth_, mask_;
  InputPort<msg::Pose> object_pose_, robot_pose_;
  InputPort<msg::RobotState> robot_state_;
  InputPort<msg::EpisodeEvent> episode_;

  BopDatasetWriter writer_;
  std::optional<FrameSelector> selector_;
  int scene_id_ = 0;
  std::optional<int64_t> scene_start_ns_;
  bool done_ = false;
  int64_t skipped_motion_ = 0, skipped_visibility_ = 0;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace pushflow::bop
