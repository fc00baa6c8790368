#include "detector_net.h"

#include "detection_decoder.h"

#include <algorithm>
#include <sstream>

namespace pushflow::cnn_detector {

std::string shape_string(const cv::Mat& blob) {
  std::ostringstream s;
  for (int d = 0; d < blob.dims; ++d) s << (d ? " x " : "") << blob.size[d];
  return blob.dims ? s.str() : "empty";
}

Status detector_shape_from_card(const model_card::ModelCardFile& card, DetectorShape* shape) {
  const int width = card.input_width(), height = card.input_height();
  PF_CHECK(width % kOutputStride == 0)
      << card.where(card.card.input_width() > 0 ? "input_width" : "input_size") << ": the detector's input width "
      << width << " must be a multiple of its output stride " << kOutputStride;
  PF_CHECK(height % kOutputStride == 0)
      << card.where(card.card.input_height() > 0 ? "input_height" : "input_size") << ": the detector's input height "
      << height << " must be a multiple of its output stride " << kOutputStride;
  *shape = {width, height};
  return Status::Ok();
}

Status DetectorNet::load(const std::string& onnx_path, const DetectorShape& shape, int warmup_runs) {
  path_ = onnx_path;
  shape_ = shape;
  try {
    net_ = cv::dnn::readNetFromONNX(onnx_path);
  } catch (const cv::Exception& e) {
    return StatusBuilder() << onnx_path << ": OpenCV DNN cannot import this ONNX file: " << e.what();
  }
  PF_CHECK(!net_.empty()) << onnx_path << ": OpenCV DNN imported an empty network";
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);

  const int dims[4] = {1, 3, shape.input_height, shape.input_width};
  const cv::Mat zeros(4, dims, CV_32F, cv::Scalar(0));
  for (int i = 0; i < std::max(warmup_runs, 1); ++i) {
    cv::Mat output;
    const Status status = run_blob(zeros, &output);
    PF_CHECK(status.ok()) << "warm-up forward pass of a zero input failed: " << status.message();
    PF_RETURN_IF_ERROR(check_output(output));
  }
  return Status::Ok();
}

Status DetectorNet::check_output(const cv::Mat& output) const {
  const int h = shape_.input_height / kOutputStride, w = shape_.input_width / kOutputStride;
  const bool fits = output.dims == 4 && output.depth() == CV_32F && output.size[0] == 1 &&
                    output.size[1] == kOutputChannels && output.size[2] == h && output.size[3] == w;
  PF_CHECK(fits) << path_ << ": the network puts out " << shape_string(output) << ", the detector's contract is 1 x "
                 << kOutputChannels << " x " << h << " x " << w << " float32 (heatmap, dx, dy, log width, log height "
                 << "at stride " << kOutputStride << " of the card's " << shape_.input_width << " x "
                 << shape_.input_height << " input)";
  return Status::Ok();
}

Status DetectorNet::run(const cv::Mat& rgb, cv::Mat* output) {
  PF_CHECK(rgb.type() == CV_8UC3 && rgb.cols == shape_.input_width && rgb.rows == shape_.input_height)
      << "the detector's input image must be CV_8UC3 (RGB8) of " << shape_.input_width << " x "
      << shape_.input_height << ", is " << rgb.cols << " x " << rgb.rows << " of type " << rgb.type();
  cv::dnn::blobFromImage(rgb, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/false, /*crop=*/false,
                         CV_32F);
  return run_blob(blob_, output);
}

Status DetectorNet::run_blob(const cv::Mat& input, cv::Mat* output) {
  try {
    net_.setInput(input);
    *output = net_.forward();
  } catch (const cv::Exception& e) {
    return StatusBuilder() << path_ << ": forward pass failed: " << e.what();
  }
  return Status::Ok();
}

}  // namespace pushflow::cnn_detector
