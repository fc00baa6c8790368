#pragma once
// pose_to_bbox: the prediction-based Region of Interest (thesis section 3.2), a >50x cheaper stand-in for a
// full-frame 2D detector.
//
//   inputs:  prediction         msg::Pose            T_W_O predicted for the frame (the latest before it)
//            image              pushflow::ImageFrame the camera frame, with K, T_R_C and T_W_C (drives the node)
//            detection          pushflow::RoiFrame   optional: a full-frame detector's RoI for the same frame
//                                                    (cnn_detector); a valid one goes out instead of the prediction's
//   outputs: roi                pushflow::RoiFrame   the RoI as one message: where the size x size crop lies
//                                                    (image = (x0, y0) + roi * scale on pixel-centre coordinates,
//                                                    roi/roi_geometry.h), the crop (same pixel type as the image)
//                                                    and the frame's camera; valid = false with a status, no crop,
//                                                    when there is no RoI
//            prediction_camera  msg::Pose            T_C_O predicted, at the frame time (for a PnP initial guess)
// Every output is stamped with the frame's timestamp.
//
// Per frame (with carry_prediction, the prediction first carried from its stamp to the frame's time on the robot's
// motion, roi/robot_motion.h): T_C_O = T_W_C^-1 T_W_O (eq. 3, T_W_C = T_W_R T_R_C stamped into the frame at capture);
// the 8 corners of the model's bounding box go to the camera frame (eqs. 4-5) and through K (eqs. 6-7); their 2D box is
// squared, padded by pad_ratio, cropped and resized bilinearly (roi/roi_frame.h). Parts outside the image take
// pad_value. A box partly behind the camera is cut at near_plane_m; a box wholly behind it, or wholly outside the
// image, or a frame without T_W_C, gives an invalid RoI; the reasons are counted and reported at close. Before the
// first prediction, frames get an invalid RoI ("no prediction").
//
// With `detection` wired (graphs/push_vision_mocap_free.pbtxt: the detector runs while the track is searching or
// lost), a valid detection of the frame is the frame's RoI and no prediction_camera goes out for it (PnP solves
// without a guess); an invalid one (the detector did not run, or found nothing) leaves the prediction's RoI.
// Metric: rois_from_detection.
//
// Example config:
//   node {
//     name: "roi" plugin: "pose_to_bbox"
//     param { key: "pad_ratio" value: "1.5" }
//     input { port: "prediction" from: "predictor.object_pose" }
//     input { port: "image" from: "world.image" }
//   }

#include "camera/pinhole_camera.h"
#include "roi/robot_motion.h"
#include "roi/roi_frame.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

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
    roi::RoiOptions roi;                   // pad_ratio, size, pad_value
    double near_plane_m = 0.05;            // box parts nearer to the camera than this are cut, m
    bool carry_prediction = false;         // carry the prediction to the frame's time on the robot's motion
  };

  PoseToBboxNode();
  const Options& options() const { return options_; }

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  InputPort<msg::Pose> prediction_port() const { return prediction_; }
  InputPort<ImageFrame> image_port() const { return image_; }
  OutputPort<RoiFrame> roi_port() const { return roi_; }
  OutputPort<msg::Pose> prediction_camera_port() const { return prediction_camera_; }

 private:
  // Why a frame has no RoI; each has a counter.
  enum Reason { kNoPrediction, kNoCameraPose, kBadInput, kBehindCamera, kOutsideImage, kNumReasons };

  // Emits roi.valid = false with `status`, counts and logs it (the first few of each reason, then every 100th).
  void emit_invalid(ProcessContext& ctx, const ImageFrame& image, Reason reason, const std::string& status);
  // Projects the model's box at T_C_O and emits the frame's RoI, or an invalid one when the box is behind the camera
  // or outside the image.
  void emit_roi(ProcessContext& ctx, const ImageFrame& image, const camera::PinholeCamera& camera,
                const Eigen::Isometry3d& T_C_O);

  InputPort<msg::Pose> prediction_;
  InputPort<ImageFrame> image_;
  InputPort<RoiFrame> detection_;
  OutputPort<RoiFrame> roi_;
  OutputPort<msg::Pose> prediction_camera_;

  Options options_;

  std::array<Eigen::Vector3d, 8> corners_O_;  // the model's bounding box, object frame, metres
  roi::RobotMotion robot_motion_;              // the robot's poses from the frames' cameras
  int64_t frames_ = 0;
  int64_t clipped_ = 0;  // valid RoIs of boxes partly behind the near plane
  int64_t from_detection_ = 0;
  std::array<int64_t, kNumReasons> invalid_{};
};

}  // namespace pushflow::pose_to_bbox
