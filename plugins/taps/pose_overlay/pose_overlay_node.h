#pragma once
// pose_overlay: a sink that saves camera frames with the vision pipeline drawn on them, for demos and papers.
//
//   inputs:  image            pushflow::ImageFrame the full camera frame (RGB8) with K and T_W_C (drives)
//            estimate_camera  msg::Pose            T_C_O estimated for the frame (pnp.object_pose_camera), the
//                                                  latest; a graph that wires it EXACT draws only frames with a pose
//            pnp_status       msg::Scalar          optional: pnp.status (one per frame pnp answered, 0 = no pose);
//                                                  drives with image, so frames without a pose are drawn too
//            roi              pushflow::RoiFrame   optional: the frame's RoI (the latest)
//            truth            msg::Pose            optional: T_W_O ground truth (interpolated at the frame)
//   outputs: none; writes out_dir/overlay_NNNN.png
//
// Per drawn frame: the RoI square (yellow), the estimate as the projected wireframe of the model's bounding box
// (green) and its axes (x red, y green, z blue), the ground truth's wireframe (thin red) with
// T_C_O = T_W_C^-1 T_W_O (the frame's camera pose), the RoI crop as an inset at the top-right corner, a legend, and a caption with
// the stamp and the estimate's error against the truth. An estimate or RoI is used only when its stamp is the
// frame's, so a sampled (LATEST_BEFORE) input never draws another frame's result.
//
// Example config (every frame pnp answered, with or without a pose):
//   node {
//     name: "overlay" plugin: "pose_overlay"
//     param { key: "out_dir" value: "demo_output/overlays" }
//     input { port: "image" from: "world.image" queue { capacity: 8 overflow: DROP_OLDEST } }
//     input { port: "pnp_status" from: "pnp.status" }
//     input { port: "estimate_camera" from: "pnp.object_pose_camera" }
//     input { port: "roi" from: "roi.roi" }
//     input { port: "truth" from: "world.object_pose_gt" }
//   }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>

namespace pushflow::pose_overlay {

class PoseOverlayNode : public Node {
 public:
  struct Options {
    std::string out_dir = "pushflow_output/overlays";  // folder for overlay_NNNN.png
    int64_t save_every_n = 5;                          // draw and save one frame in n; 0: none
    int64_t max_frames = 30;                           // overlays written at most; 0: unlimited
    // Object model PLY whose bounding box is drawn: a path or a shared asset name (pushflow::resolve_path).
    std::string model = "obj_000001.ply";
    double model_metres_per_unit = 0.001;  // metres per model unit (BOP models are in millimetres)
    int inset_px = 160;                    // side of the RoI inset at the top-right corner, px; 0: none
  };

  PoseOverlayNode();
  const Options& options() const { return options_; }

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  InputPort<ImageFrame> image_;
  InputPort<msg::Pose> estimate_;
  InputPort<msg::Scalar> pnp_status_;
  InputPort<RoiFrame> roi_;
  InputPort<msg::Pose> truth_;

  Options options_;

  std::array<Eigen::Vector3d, 8> corners_O_;  // the model's bounding box, object frame, metres
  double axis_length_m_ = 0.1;
  int64_t frames_ = 0;   // firings seen
  int64_t written_ = 0;  // overlays written
  bool warned_truth_without_camera_pose_ = false;
};

}  // namespace pushflow::pose_overlay
