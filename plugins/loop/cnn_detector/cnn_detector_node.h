#pragma once
// cnn_detector: the full-frame baseline the thesis compares pose_to_bbox against. A learned 2D detector
// (CenterNet-style, one object) runs on every whole camera frame with OpenCV DNN on the CPU; its box becomes a RoI
// made exactly as pose_to_bbox makes one, so either node can feed zebrapose with one node edit in a graph.
//
//   inputs:  image        pushflow::ImageFrame  the camera frame, CV_8UC3 RGB, any size (drives the node)
//            enable       msg::Scalar           optional: the network runs only while the latest value is non-zero
//                                               (the track plugin's `detect`)
//   outputs: roi        pushflow::RoiFrame    the RoI as one message: where the size x size crop lies
//                                             (roi/roi_geometry.h), the crop and the frame's camera; valid = false
//                                             with a status, no crop, when there is no RoI
//            score      msg::Scalar           the best heatmap score of the frame (sigmoid), every frame
// Every output is stamped with the frame's timestamp; the RoI is made as pose_to_bbox makes it (roi/roi_frame.h).
//
// Per frame: letterbox the frame into the card's W x H input (letterbox.h), one forward pass (detector_net.h), the
// best heatmap cell's box (detection_decoder.h) back to frame pixels, then pose_to_bbox's square, pad and crop. A
// best score below min_score, a box outside the frame, or a bad frame gives no RoI; the reasons are counted and
// reported at close. No prediction, robot pose or ground truth is read.
//
// As the finder of a lost box (graphs/push_vision_mocap_free.pbtxt): with `enable` wired, the network runs only
// while it is non-zero (the track asks for detections while the box is searched for, lost, or newly found), on the
// first and then every search_every_n-th frame of such a stretch; the other frames get valid = false ("not run:
// ...") at once, so the loop pays for the detector only while it needs it. Metrics: frames_run, frames_skipped.
//
// open() reads the model card (`model`), checks the ONNX file's SHA-256, loads the network and checks its output
// shape on warm-up passes: a bad model fails at open, never at a frame.
//
// Example config:
//   node {
//     name: "roi" plugin: "cnn_detector"
//     param { key: "model" value: "plugins/loop/cnn_detector/assets/cnn_detector.model.pbtxt" }
//     input { port: "image" from: "world.image" }
//   }

#include "detector_net.h"

#include "model_card/model_card.h"
#include "roi/roi_frame.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <array>
#include <cstdint>
#include <string>

namespace pushflow::cnn_detector {

class CnnDetectorNode : public Node {
 public:
  struct Options {
    // Model card (.model.pbtxt) naming the detector's ONNX network (relative paths: working directory, then the
    // source tree).
    std::string model = "plugins/loop/cnn_detector/assets/cnn_detector.model.pbtxt";
    int threads = 1;                  // OpenCV threads (cv::setNumThreads: process-wide)
    double min_score = 0.3;           // best scores below it give no RoI
    roi::RoiOptions roi;              // pad_ratio, size, pad_value: the RoI as pose_to_bbox makes it
    int warmup_runs = 2;              // forward passes of a zero input at open
    int search_every_n = 1;           // with enable: run on every Nth frame of a stretch where it is non-zero
  };

  CnnDetectorNode();
  const Options& options() const { return options_; }

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  InputPort<ImageFrame> image_port() const { return image_; }
  OutputPort<RoiFrame> roi_port() const { return roi_; }
  OutputPort<msg::Scalar> score_port() const { return score_; }

  // After open(): the card.
  const model_card::ModelCardFile& card() const { return card_; }

 private:
  // Why a frame has no RoI; each has a counter.
  enum Reason { kBadInput, kLowScore, kOutsideImage, kNumReasons };

  // Emits roi.valid = false with `status`, counts and logs it (the first few of each reason, then every 100th).
  void emit_invalid(ProcessContext& ctx, const ImageFrame& image, Reason reason, const std::string& status);

  // Whether the network runs on this frame (the enable gate); counts the frames.
  bool should_run(ProcessContext& ctx);

  InputPort<ImageFrame> image_;
  InputPort<msg::Scalar> enable_;
  OutputPort<RoiFrame> roi_;
  OutputPort<msg::Scalar> score_;

  Options options_;

  model_card::ModelCardFile card_;
  DetectorNet net_;
  cv::Mat input_;  // the letterboxed frame, reused
  int64_t frames_ = 0;
  int64_t frames_skipped_ = 0;
  int64_t search_frames_ = 0;  // frames of the current stretch enabled
  double score_sum_ = 0;  // over the RoIs
  std::array<int64_t, kNumReasons> invalid_{};
};

}  // namespace pushflow::cnn_detector
