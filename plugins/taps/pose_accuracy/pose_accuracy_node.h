#pragma once
// pose_accuracy: scores camera-frame pose estimates against the ground truth as BOP does. Writes one BOP results
// CSV row per estimate (scene_id,im_id,obj_id,score,R,t,time) and records ADD, the thesis' AUC of ADD (recall
// averaged over 0.02..0.10 d) and BOP's recall at 0.1 d as run metrics, so `--trials` reports them. The frame's RoI
// carries the frame's camera (K and T_W_C), which places the true pose in the camera frame; a valid RoI is also
// scored: the mIoU of that RoI against the RoI the ground-truth pose would have given.
// The rows' scene_id and im_id are the parameter and a frame counter, unless a dataset player says which BOP image a
// frame is (bop_player's scene_id and im_id outputs), so that the rows match the dataset's ground truth.
//
//   estimate_camera (Pose T_C_O) ------+
//   truth (Pose T_W_O) ----------------+--> pose_accuracy --> run metrics, BOP results CSV
//   roi (RoiFrame: geometry + camera) -+
//   scene_id, im_id (optional) --------+
//
// Example graph snippet:
//   node { name: "accuracy" plugin: "pose_accuracy"
//          input { port: "estimate_camera" from: "pnp.object_pose_camera" }
//          input { port: "truth" from: "world.object_pose_gt" }
//          input { port: "roi" from: "roi.roi" } }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <pose_metrics/bop_results.h>
#include <pose_metrics/box_iou.h>
#include <camera/pinhole_camera.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow {

class PoseAccuracy : public Node {
 public:
  struct Options {
    double pad_ratio = 1.5;                             // padding of the ground-truth RoI, as pose_to_bbox's
    std::string model = "obj_000001.ply";              // object model PLY, mm: a path or a shared asset name
    std::string results_csv;                            // BOP results CSV to write; empty: none
    int64_t scene_id = 1;                               // scene_id of the CSV rows (unless the input says)
    int64_t obj_id = 1;                                 // obj_id of the CSV rows
  };

  PoseAccuracy();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // The square, padded box around the projected corners of the object at its true pose (corners behind the camera
  // are left out).
  pose_metrics::Box2d truth_roi_box(const Eigen::Isometry3d& T_C_O, const camera::PinholeCamera& camera,
                               double pad_ratio) const;

  Options options_;
  InputPort<msg::Pose> estimate_, truth_;
  InputPort<RoiFrame> roi_;
  InputPort<msg::Scalar> scene_id_in_, im_id_in_;
  std::vector<Eigen::Vector3d> points_m_;
  double diameter_m_ = 0;
  std::vector<Eigen::Vector3d> box_corners_m_;
  std::vector<double> errors_m_, ious_;
  pose_metrics::BopResultsWriter writer_;
  int frame_ = 0;
};

}  // namespace pushflow
