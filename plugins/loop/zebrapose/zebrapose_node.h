#pragma once
// zebrapose: the dense-correspondence CNN (ZebraPose-style) on the CPU. Per RoI it runs the network on the RoI
// image, reads the object mask and the surface code bits from its output, and turns every mask cell whose code names
// a non-empty class into one 2D-3D pair. A drop-in for render_codes, without ground truth.
//
//   inputs:  roi              pushflow::RoiFrame     the RoI: geometry and crop (CV_8UC3 RGB, input_size x
//                                                    input_size), e.g. pose_to_bbox.roi; drives the node
//   outputs: correspondences  msg::Correspondences   image pixels (u, v) <-> object points (x, y, z), stamped with
//                                                    the RoI's time, frame_id "C", with the frame's camera (K, T_R_C,
//                                                    T_W_C); no pairs when the RoI is invalid
//
// open() reads the model card (`model`, plugins/lib/model_card), checks its files, the fields a code network needs
// (code_net_shape_from_card), the ONNX file's SHA-256 and the code book's levels, loads the network with OpenCV DNN
// and checks its output shape on warm-up passes: a bad model fails at open, never at a frame.
//
// Example config:
//   node {
//     name: "codes" plugin: "zebrapose"
//     param { key: "model" value: "plugins/loop/zebrapose/assets/zebrapose_small.model.pbtxt" }
//     input { port: "roi" from: "roi.roi" }
//   }

#include "code_net.h"

#include "model_card/model_card.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include "surface_codes/code_book.h"

namespace pushflow::zebrapose {

using model_card::ModelCardFile;

class ZebraPoseNode : public Node {
 public:
  struct Options {
    std::string model = "plugins/loop/zebrapose/assets/zebrapose_small.model.pbtxt";  // model card (.model.pbtxt)
    int code_bits = 0;                  // bit channels to decode, most significant first; 0: all the model's
    int threads = 1;                    // OpenCV threads (cv::setNumThreads: process-wide)
    double mask_threshold_logit = 0.0;  // mask logits above it are object cells (0: probability 0.5)
    int warmup_runs = 2;                // forward passes of a zero input at open
  };

  ZebraPoseNode();
  const Options& options() const { return options_; }

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  InputPort<RoiFrame> roi_port() const { return roi_; }
  OutputPort<msg::Correspondences> correspondences_port() const { return correspondences_; }

  // After open(): the card, and the code book the bits are decoded with (truncated to the decoded bits).
  const ModelCardFile& model_card() const { return card_; }
  const surface_codes::CodeBook& decode_book() const { return book_; }
  int decoded_bits() const { return decoded_bits_; }

 private:
  // Emits a set of correspondences without pairs (so consumers see every RoI answered) and logs why, sparingly.
  void emit_empty(ProcessContext& ctx, const RoiFrame& roi, const std::string& why);

  InputPort<RoiFrame> roi_;
  OutputPort<msg::Correspondences> correspondences_;

  Options options_;

  ModelCardFile card_;
  CodeNet net_;
  surface_codes::CodeBook book_;
  int decoded_bits_ = 0;
  int64_t rois_ = 0, empty_ = 0, pairs_ = 0;
};

}  // namespace pushflow::zebrapose
