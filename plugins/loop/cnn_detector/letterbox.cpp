#include "letterbox.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace pushflow::cnn_detector {

Letterbox::Letterbox(int frame_width, int frame_height, int input_width, int input_height)
    : frame_width_(frame_width), frame_height_(frame_height), input_width_(input_width), input_height_(input_height) {
  const double s = std::min(static_cast<double>(input_width) / frame_width,
                            static_cast<double>(input_height) / frame_height);
  resized_width_ = std::clamp(static_cast<int>(std::lround(frame_width * s)), 1, input_width);
  resized_height_ = std::clamp(static_cast<int>(std::lround(frame_height * s)), 1, input_height);
  scale_x_ = static_cast<double>(resized_width_) / frame_width;
  scale_y_ = static_cast<double>(resized_height_) / frame_height;
}

void Letterbox::apply(const cv::Mat& frame, cv::Mat* input) const {
  input->create(input_height_, input_width_, frame.type());
  // Zero only the border: the resize writes the rest.
  if (resized_width_ < input_width_) {
    (*input)(cv::Rect(resized_width_, 0, input_width_ - resized_width_, input_height_)).setTo(cv::Scalar::all(0));
  }
  if (resized_height_ < input_height_) {
    (*input)(cv::Rect(0, resized_height_, resized_width_, input_height_ - resized_height_))
        .setTo(cv::Scalar::all(0));
  }
  cv::Mat resized = (*input)(cv::Rect(0, 0, resized_width_, resized_height_));
  if (resized_width_ == frame.cols && resized_height_ == frame.rows) {
    frame.copyTo(resized);
  } else {
    cv::resize(frame, resized, resized.size(), 0, 0, cv::INTER_LINEAR);  // writes into the view: same size and type
  }
}

roi::ImageBox Letterbox::to_frame(const roi::ImageBox& b) const {
  return {(b.u_min + 0.5) / scale_x_ - 0.5, (b.v_min + 0.5) / scale_y_ - 0.5, (b.u_max + 0.5) / scale_x_ - 0.5,
          (b.v_max + 0.5) / scale_y_ - 0.5};
}

roi::ImageBox Letterbox::to_input(const roi::ImageBox& b) const {
  return {(b.u_min + 0.5) * scale_x_ - 0.5, (b.v_min + 0.5) * scale_y_ - 0.5, (b.u_max + 0.5) * scale_x_ - 0.5,
          (b.v_max + 0.5) * scale_y_ - 0.5};
}

}  // namespace pushflow::cnn_detector
