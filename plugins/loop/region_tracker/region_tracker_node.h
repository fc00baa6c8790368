#pragma once
// region_tracker: the box pose from the colours around its contour (plugins/lib/region_tracking: a sparse-viewpoint
// region tracker after SRT3D), seeded by the loop's prediction; in place of the CNN and PnP.
//
//   inputs                                  outputs
//   image     ImageFrame (drives)       ->  object_pose_camera  msg::Pose    T_C_O
//   seed      msg::Pose (optional)          object_pose         msg::Pose    T_W_O (frames with T_W_C only)
//   reseed    msg::Pose (optional)          confidence          msg::Scalar  [0, 1], every tracked frame
//   sequence  msg::Scalar (optional)
//
// The seed of a frame is a new `reseed` packet (an absolute pose from another estimator, CNN + PnP, that corrects
// the tracker's drift: T_C_O or T_W_O), else a new `seed` packet (the predictor's T_W_O, or a T_C_O), else the
// node's last pose (T_W_O moved into the frame's camera when the frames carry T_W_C; in a push the box rides on the
// bumper, so it barely moves in the camera). Without any, the frame is skipped. A change of `sequence`'s value (a
// BOP scene id) starts afresh: colours and last pose forgotten. A frame whose confidence is below min_confidence
// gives no pose, and the last confident pose stays the
// fallback seed (a black frame's result is anywhere). A frame the tracker cannot track (the contour off the
// image, a seed behind the camera) gives no pose either; that is data, logged and counted, not a node error. A frame
// without usable intrinsics is an error.
//
// Metrics at close: frames, poses, frames_without_seed, low_confidence, no_pose, seeded_by_prediction,
// seeded_by_reseed, seeded_by_last_pose, sequences, confidence_mean.
//
// Example:
//   node {
//     name: "tracker" plugin: "region_tracker"
//     input { port: "image" from: "world.image" }
//     input { port: "seed" from: "predictor.object_pose" back_edge: true }
//   }

#include "region_tracking/region_tracker.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::region_tracker {

class RegionTrackerNode : public Node {
 public:
  struct Options {
    std::string model = "plugins/loop/region_tracker/assets/obj_000001.pfcontour";
    std::string mesh = "obj_000001.ply";  // the mesh the contour model must have been built from
    std::vector<double> scales = {5, 3, 2, 1};
    region_tracking::RegionTrackerOptions tracker;
    double min_confidence = 0.5;
  };

  RegionTrackerNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // The frame's seed T_C_O; false when there is none.
  bool seed_for(ProcessContext& ctx, const Eigen::Isometry3d* T_W_C, Eigen::Isometry3d* T_C_O);
  // A new packet on `port` as T_C_O; false (with a warning for an unusable one) when there is none.
  bool new_pose(ProcessContext& ctx, InputPort<msg::Pose> port, const char* name, const Eigen::Isometry3d* T_W_C,
                Eigen::Isometry3d* T_C_O);

  InputPort<ImageFrame> image_;
  InputPort<msg::Pose> seed_;
  InputPort<msg::Pose> reseed_;
  InputPort<msg::Scalar> sequence_;
  OutputPort<msg::Pose> object_pose_camera_;
  OutputPort<msg::Pose> object_pose_;
  OutputPort<msg::Scalar> confidence_;

  Options options_;
  std::unique_ptr<region_tracking::RegionTracker> tracker_;
  bool have_last_ = false;
  Eigen::Isometry3d last_T_C_O_, last_T_W_O_;
  bool last_in_world_ = false;
  int64_t frames_ = 0, poses_ = 0, without_seed_ = 0, low_confidence_ = 0, no_pose_ = 0;
  int64_t by_prediction_ = 0, by_reseed_ = 0, by_last_pose_ = 0, sequences_ = 0;
  double sequence_id_ = std::nan("");
  double confidence_sum_ = 0;
};

}  // namespace pushflow::region_tracker
