#include "code_net.h"

#include <algorithm>
#include <sstream>

namespace pushflow::zebrapose {

std::string shape_string(const cv::Mat& blob) {
  std::ostringstream s;
  for (int d = 0; d < blob.dims; ++d) s << (d ? " x " : "") << blob.size[d];
  return blob.dims ? s.str() : "empty";
}

Status code_net_shape_from_card(const model_card::ModelCardFile& card_file, CodeNetShape* shape) {
  const model::ModelCard& card = card_file.card;
  PF_CHECK(card.input_size() > 0 && card_file.input_width() == card.input_size() &&
           card_file.input_height() == card.input_size())
      << card_file.where("input_size") << ": a code network's input is square, input_size a side (positive), is "
      << card_file.input_width() << " x " << card_file.input_height() << " (input_size " << card.input_size() << ")";
  PF_CHECK(card.output_size() > 0 && card.input_size() % card.output_size() == 0)
      << card_file.where("output_size") << ": output_size must be positive and divide input_size "
      << card.input_size() << ", is " << card.output_size();
  PF_CHECK(card.code_bits() >= 1 && card.code_bits() <= 24)
      << card_file.where("code_bits") << ": code_bits must be 1..24 for a code network, is " << card.code_bits();
  PF_CHECK(!card.codes_file().empty()) << card_file.where("codes_file")
                                       << ": codes_file is not set (a code network needs its code book)";
  *shape = {card.input_size(), card.output_size(), card.code_bits()};
  return Status::Ok();
}

Status CodeNet::load(const std::string& onnx_path, const CodeNetShape& shape, int warmup_runs) {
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

  const int dims[4] = {1, 3, shape.input_size, shape.input_size};
  const cv::Mat zeros(4, dims, CV_32F, cv::Scalar(0));
  for (int i = 0; i < std::max(warmup_runs, 1); ++i) {
    cv::Mat logits;
    const Status status = run_blob(zeros, &logits);
    PF_CHECK(status.ok()) << "warm-up forward pass of a zero input failed: " << status.message();
    PF_RETURN_IF_ERROR(check_output(logits));
  }
  return Status::Ok();
}

Status CodeNet::check_output(const cv::Mat& logits) const {
  const int c = 1 + shape_.code_bits, m = shape_.output_size;
  const bool fits = logits.dims == 4 && logits.depth() == CV_32F && logits.size[0] == 1 && logits.size[1] == c &&
                    logits.size[2] == m && logits.size[3] == m;
  PF_CHECK(fits) << path_ << ": the network puts out " << shape_string(logits) << ", the model card says 1 x " << c
                 << " x " << m << " x " << m << " (1 mask + code_bits " << shape_.code_bits << " channels, output_size "
                 << m << ") float32";
  return Status::Ok();
}

Status CodeNet::run(const cv::Mat& rgb, cv::Mat* logits) {
  PF_CHECK(rgb.type() == CV_8UC3 && rgb.cols == shape_.input_size && rgb.rows == shape_.input_size)
      << "the RoI image must be CV_8UC3 (RGB8) of " << shape_.input_size << " x " << shape_.input_size
      << " (the model's input_size), is " << rgb.cols << " x " << rgb.rows << " of type " << rgb.type()
      << " (set pose_to_bbox's size to " << shape_.input_size << ")";
  return run_blob(cv::dnn::blobFromImage(rgb, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/false,
                                         /*crop=*/false, CV_32F),
                  logits);
}

Status CodeNet::run_blob(const cv::Mat& input, cv::Mat* logits) {
  try {
    net_.setInput(input);
    *logits = net_.forward();
  } catch (const cv::Exception& e) {
    return StatusBuilder() << path_ << ": forward pass failed: " << e.what();
  }
  return Status::Ok();
}

}  // namespace pushflow::zebrapose
