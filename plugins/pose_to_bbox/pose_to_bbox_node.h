#pragma once
// pose_to_bbox: the prediction-based Region of Interest (thesis section 3.2), a >50x cheaper stand-in for a
// full-frame 2D detector.
//
//   inputs:  prediction         msg::Pose            T_W_O predicted for the frame (the latest before it)
//            image              pushflow::ImageFrame the camera frame, with K and T_R_C (drives the node)
//            robot_pose         msg::Pose            T_W_R, interpolated at the frame time
//   outputs: roi_image          pushflow::ImageFrame size x size crop (same pixel type as the image; its camera is
//                                                    the full image's, K unchanged); only for a valid RoI
//            roi                msg::Roi             where the crop lies: image = (x0, y0) + roi * scale on
//                                                    pixel-centre coordinates (surface_codes/roi_geometry.h);
//                                                    valid = false with a status when there is no RoI
//            prediction_camera  msg::Pose            T_C_O predicted, at the frame time (for a PnP initial guess)
// Every output is stamped with the frame's timestamp.
//
// Per frame: T_C_O = T_R_C^-1 T_W_R^-1 T_W_O (eq. 3); the 8 corners of the model's bounding box go to the camera
// frame (eqs. 4-5) and through K (eqs. 6-7); their 2D box is squared, padded by pad_ratio, cropped and resized
// bilinearly (crop_roi). Parts outside the image take pad_value. A box partly behind the camera is cut at
// near_plane_m; a box wholly behind it, or wholly outside the image, gives no RoI image and an invalid roi; the
// reasons are counted and reported at close.
//
// Example config:
//   node {
//     name: "roi" plugin: "pose_to_bbox"
//     param { key: "pad_ratio" value: "1.5" }
//     input { port: "prediction" from: "predictor.object_pose" }
//     input { port: "image" from: "world.image" }
//     input { port: "robot_pose" from: "world.robot_pose" }
//   }

#include "roi_output.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>

namespace pushflow::pose_to_bbox {

class PoseToBboxNode : public Node {
 public:
  struct Options {
    // Object model PLY whose bounding box is projected (relative paths: working directory, then the source tree).
    std::string model = "obj_000001.ply";
    double model_metres_per_unit = 0.001;  // metres per model unit (BOP models are in millimetres)
    RoiOptions roi;                        // pad_ratio, size, pad_value
    double near_plane_m = 0.05;            // box parts nearer to the camera than this are cut, m
  };

  PoseToBboxNode();
  const Options& options() const { return options_; }

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  InputPort<msg::Pose> prediction_port() const { return prediction_; }
  InputPort<ImageFrame> image_port() const { return image_; }
  InputPort<msg::Pose> robot_pose_port() const { return robot_pose_; }
  OutputPort<ImageFrame> roi_image_port() const { return roi_image_; }
  OutputPort<msg::Roi> roi_port() const { return roi_; }
  OutputPort<msg::Pose> prediction_camera_port() const { return prediction_camera_; }

 private:
  // Why a frame has no RoI; each has a counter.
  enum Reason { kNoPrediction, kNoRobotPose, kBadInput, kBehindCamera, kOutsideImage, kNumReasons };

  // Emits roi.valid = false with `status`, counts and logs it (the first few of each reason, then every 100th).
  void emit_invalid(ProcessContext& ctx, Reason reason, const std::string& status);

  InputPort<msg::Pose> prediction_;
  InputPort<ImageFrame> image_;
  InputPort<msg::Pose> robot_pose_;
  OutputPort<ImageFrame> roi_image_;
  OutputPort<msg::Roi> roi_;
  OutputPort<msg::Pose> prediction_camera_;

  Options options_;

  std::array<Eigen::Vector3d, 8> corners_O_;  // the model's bounding box, object frame, metres
  int64_t frames_ = 0;
  int64_t clipped_ = 0;  // valid RoIs of boxes partly behind the near plane
  std::array<int64_t, kNumReasons> invalid_{};
};

}  // namespace pushflow::pose_to_bbox
