#pragma once
// pose_overlay: a sink that saves camera frames with the vision pipeline drawn on them, for demos and papers.
//
//   inputs:  image            pushflow::ImageFrame the full camera frame (RGB8) with K and T_R_C (EXACT: drives)
//            estimate_camera  msg::Pose            T_C_O estimated for the frame (pnp.object_pose_camera); EXACT
//                                                  (drives with image), or LATEST_BEFORE when pnp_status drives
//            pnp_status       msg::Scalar          optional: pnp.status (one per frame pnp answered, 0 = no pose);
//                                                  EXACT, so frames without a pose are drawn too
//            roi              msg::Roi             optional: the frame's RoI (LATEST_BEFORE)
//            truth            msg::Pose            optional: T_W_O ground truth (LATEST_BEFORE, interpolate: true)
//            robot_pose       msg::Pose            optional, needed with truth: T_W_R (LATEST_BEFORE, interpolate)
//            camera_info      msg::CameraInfo      optional: K and T_R_C (LATEST_BEFORE); else the image's camera
//   outputs: none; writes out_dir/overlay_NNNN.png
//
// Per drawn frame: the RoI square (yellow), the estimate as the projected wireframe of the model's bounding box
// (green) and its axes (x red, y green, z blue), the ground truth's wireframe (thin red) with
// T_C_O = T_R_C^-1 T_W_R^-1 T_W_O, the RoI crop as an inset at the top-right corner, a legend, and a caption with
// the stamp and the estimate's error against the truth. An estimate or RoI is used only when its stamp is the
// frame's, so a sampled (LATEST_BEFORE) input never draws another frame's result.
//
// Example config (every frame pnp answered, with or without a pose):
//   node {
//     name: "overlay" plugin: "pose_overlay"
//     param { key: "out_dir" value: "demo_output/overlays" }
//     input { port: "image" from: "world.image" queue { capacity: 8 overflow: DROP_OLDEST } }
//     input { port: "pnp_status" from: "pnp.status" }
//     input { port: "estimate_camera" from: "pnp.object_pose_camera" policy: LATEST_BEFORE }
//     input { port: "roi" from: "roi.roi" policy: LATEST_BEFORE }
//     input { port: "truth" from: "world.object_pose_gt" policy: LATEST_BEFORE interpolate: true }
//     input { port: "robot_pose" from: "world.robot_pose" policy: LATEST_BEFORE interpolate: true }
//     input { port: "camera_info" from: "world.camera_info" policy: LATEST_BEFORE }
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
  PoseOverlayNode();

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  InputPort<ImageFrame> image_;
  InputPort<msg::Pose> estimate_;
  InputPort<msg::Scalar> pnp_status_;
  InputPort<msg::Roi> roi_;
  InputPort<msg::Pose> truth_;
  InputPort<msg::Pose> robot_pose_;
  InputPort<msg::CameraInfo> camera_info_;

  Param<std::string> out_dir_;
  Param<int64_t> save_every_n_;
  Param<int64_t> max_frames_;
  Param<std::string> model_;
  Param<double> model_metres_per_unit_;
  Param<int64_t> inset_px_;

  std::array<Eigen::Vector3d, 8> corners_O_;  // the model's bounding box, object frame, metres
  double axis_length_m_ = 0.1;
  std::string dir_;
  int64_t frames_ = 0;   // firings seen
  int64_t written_ = 0;  // overlays written
  bool warned_truth_without_robot_ = false;
};

}  // namespace pushflow::pose_overlay
