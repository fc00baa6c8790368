#pragma once
// The image port type: pixels stay a cv::Mat on every hop (shared, never copied); the codec turns a frame into
// msg::Image only when it is recorded.

#include <pushflow/messages.pb.h>
#include <pushflow/port_type.h>

#include <opencv2/core.hpp>

namespace pushflow {

struct ImageFrame {
  cv::Mat pixels;          // RGB8 (CV_8UC3) unless a port's doc says otherwise
  msg::CameraInfo camera;  // intrinsics at this image's resolution, and T_R_C
};

template <>
struct PortTraits<ImageFrame> {
  static std::string name() { return "pushflow.ImageFrame"; }
  static bool encode(const ImageFrame& v, std::string* bytes);
  static bool decode(const std::string& bytes, ImageFrame* v);
};

}  // namespace pushflow
