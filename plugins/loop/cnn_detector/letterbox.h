#pragma once
// The letterbox of a camera frame into the detector's W x H input, and its pixel map (contract in README.md).
//
// The frame is resized by s = min(W / frame_w, H / frame_h) to (round(frame_w s), round(frame_h s)) with
// cv::resize INTER_LINEAR and placed at the top-left corner of a zero image. With pixel-centre coordinates
// (roi/roi_geometry.h) input and frame pixels relate per axis as
//     p_in = (p_frame + 0.5) * s_axis - 0.5,   s_axis = resized size / frame size (exact after rounding),
// which is the map cv::resize samples with.

#include "roi/roi_projection.h"

#include <opencv2/core.hpp>

namespace pushflow::cnn_detector {

class Letterbox {
 public:
  // Inputs: the frame's and the input's sizes in pixels, all positive.
  Letterbox(int frame_width, int frame_height, int input_width, int input_height);

  int frame_width() const { return frame_width_; }
  int frame_height() const { return frame_height_; }
  int resized_width() const { return resized_width_; }
  int resized_height() const { return resized_height_; }
  double scale_x() const { return scale_x_; }  // resized_width / frame_width
  double scale_y() const { return scale_y_; }  // resized_height / frame_height

  // Inputs: `frame` of frame_width x frame_height (any type cv::resize takes).
  // Outputs: `*input` input_width x input_height of the frame's type: the resized frame at the top-left, zero
  // elsewhere. Its buffer is reused when it already has that size and type.
  void apply(const cv::Mat& frame, cv::Mat* input) const;

  // A box in input pixels to frame pixels, and back (pixel-centre coordinates).
  roi::ImageBox to_frame(const roi::ImageBox& input_box) const;
  roi::ImageBox to_input(const roi::ImageBox& frame_box) const;

 private:
  int frame_width_, frame_height_, input_width_, input_height_;
  int resized_width_, resized_height_;
  double scale_x_, scale_y_;
};

}  // namespace pushflow::cnn_detector
