#include "code_net.h"

#include <sstream>

namespace pushflow::zebrapose {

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
  shape_ = shape;
  const int c = 1 + shape.code_bits, m = shape.output_size;
  std::ostringstream contract;
  contract << "the model card says 1 x " << c << " x " << m << " x " << m << " (1 mask + code_bits "
           << shape.code_bits << " channels, output_size " << m << ") float32";
  return net_.load(onnx_path, {1, 3, shape.input_size, shape.input_size}, {1, c, m, m}, contract.str(), warmup_runs);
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

Status CodeNet::run_blob(const cv::Mat& input, cv::Mat* logits) { return net_.forward(input, logits); }

}  // namespace pushflow::zebrapose
