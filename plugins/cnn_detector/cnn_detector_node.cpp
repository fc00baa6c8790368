#include "cnn_detector_node.h"

#include "detection_decoder.h"
#include "letterbox.h"

#include "surface_codes/asset_path.h"

#include <opencv2/core/utility.hpp>
#include <spdlog/spdlog.h>

#include <iomanip>
#include <sstream>

namespace pushflow::cnn_detector {
namespace {

const char* const kReasonNames[] = {"bad input", "no detection", "outside the image"};

// "<prefix>0.12<suffix>": a score in a status, two decimals.
std::string with_score(const std::string& prefix, double score, const std::string& suffix) {
  std::ostringstream s;
  s << prefix << std::fixed << std::setprecision(2) << score << suffix;
  return s.str();
}

}  // namespace

CnnDetectorNode::CnnDetectorNode() {
  image_ = declare_input<ImageFrame>("image", "camera frame, RGB8, any size; drives the node (EXACT)");
  roi_image_ = declare_output<ImageFrame>("roi_image", "size x size crop around the detected object; valid RoIs only");
  roi_ = declare_output<msg::Roi>("roi", "RoI geometry: image = (x0, y0) + roi * scale (pixel centres); valid flag");
  score_ = declare_output<msg::Scalar>("score", "the frame's best detection score (sigmoid of the heatmap logit)");

  model_ = declare_param<std::string>("model", "plugins/cnn_detector/assets/cnn_detector.model.pbtxt",
                                      "model card (.model.pbtxt) naming the detector's ONNX network (relative "
                                      "paths: working directory, then the source tree)");
  threads_ = declare_param<int64_t>("threads", 1, "OpenCV threads (cv::setNumThreads: process-wide)", {1, 64});
  min_score_ = declare_param<double>("min_score", 0.3, "best scores below it give no RoI", {0.0, 1.0});
  pad_ratio_ =
      declare_param<double>("pad_ratio", 1.5, "side of the RoI over the larger side of the 2D box", {1.0, 10.0});
  size_ = declare_param<int64_t>("size", 256, "RoI image side, pixels (the pose network's input size)", {8, 4096});
  pad_value_ = declare_param<double>("pad_value", 0.0, "value of RoI pixels outside the image", {0.0, 65535.0});
  warmup_runs_ = declare_param<int64_t>("warmup_runs", 2, "forward passes of a zero input at open", {1, 10});
}

Status CnnDetectorNode::open(Context& ctx) {
  PF_RETURN_IF_ERROR(model_card::read_model_card(surface_codes::resolve_asset_path(ctx.param(model_)), &card_));
  DetectorShape shape;
  PF_RETURN_IF_ERROR(detector_shape_from_card(card_, &shape));
  PF_RETURN_IF_ERROR(model_card::check_onnx_sha256(card_));
  cv::setNumThreads(static_cast<int>(ctx.param(threads_)));
  Status loaded = net_.load(card_.onnx_path, shape, static_cast<int>(ctx.param(warmup_runs_)));
  if (!loaded.ok()) return loaded.prepend("model card " + card_.path + ": ");
  ctx.log().info("detector '{}' ({}): {} x {} in, {} x {} x {} out", card_.card.name(), card_.onnx_path,
                 shape.input_width, shape.input_height, kOutputChannels, shape.input_height / kOutputStride,
                 shape.input_width / kOutputStride);
  return Status::Ok();
}

void CnnDetectorNode::emit_invalid(ProcessContext& ctx, Reason reason, const std::string& status) {
  const int64_t count = ++invalid_[reason];
  if (count <= 3 || count % 100 == 0) {
    ctx.log().warn("frame at {} ns: no RoI, {} ({} such frames so far)", ctx.stamp_ns(), status, count);
  }
  pose_to_bbox::emit_no_roi(ctx, {roi_image_, roi_}, static_cast<int>(ctx.param(size_)), status);
}

Status CnnDetectorNode::process(ProcessContext& ctx) {
  ++frames_;
  const ImageFrame* image = ctx.input(image_);
  if (!image) return Status::Error("fired without an image");
  const cv::Mat& frame = image->pixels;
  if (frame.empty() || frame.type() != CV_8UC3) {
    const std::string why = frame.empty() ? "image has no pixels"
                                          : "image must be CV_8UC3 (RGB8), is of type " + std::to_string(frame.type());
    emit_invalid(ctx, kBadInput, why);
    return Status::Error(why);
  }

  const DetectorShape& shape = net_.shape();
  const Letterbox letterbox(frame.cols, frame.rows, shape.input_width, shape.input_height);
  letterbox.apply(frame, &input_);
  cv::Mat output;
  Detection detection;
  Status status = net_.run(input_, &output);
  if (status.ok()) status = decode_detection(output, &detection);
  if (!status.ok()) {
    emit_invalid(ctx, kBadInput, status.message());
    return status;
  }

  const pose_to_bbox::ImageBox box = letterbox.to_frame(detection.box);
  if (detection.score < ctx.param(min_score_)) {
    emit_invalid(ctx, kLowScore, with_score("no detection (best score ", detection.score, ")"));
  } else if (!pose_to_bbox::overlaps_image(box, frame.cols, frame.rows)) {
    emit_invalid(ctx, kOutsideImage, with_score("detected box is outside the image (score ", detection.score, ")"));
  } else {
    const pose_to_bbox::RoiOptions options{ctx.param(pad_ratio_), static_cast<int>(ctx.param(size_)),
                                           ctx.param(pad_value_)};
    pose_to_bbox::emit_roi(ctx, {roi_image_, roi_}, *image, box, options,
                           with_score("ok, score ", detection.score, ""));
    score_sum_ += detection.score;
  }

  msg::Scalar score;
  score.mutable_header()->set_stamp_ns(ctx.stamp_ns());
  score.set_value(detection.score);
  ctx.emit(score_, std::move(score));
  return Status::Ok();
}

Status CnnDetectorNode::close(Context& ctx) {
  int64_t invalid = 0;
  for (int64_t n : invalid_) invalid += n;
  const int64_t rois = frames_ - invalid;
  ctx.log().info("{} frames, {} RoIs (mean score {:.2f}), {} without: {} {}, {} {}, {} {}", frames_, rois,
                 rois > 0 ? score_sum_ / rois : 0.0, invalid, invalid_[kBadInput], kReasonNames[kBadInput],
                 invalid_[kLowScore], kReasonNames[kLowScore], invalid_[kOutsideImage], kReasonNames[kOutsideImage]);
  return Status::Ok();
}

}  // namespace pushflow::cnn_detector
