#pragma once
// The image port types: pixels stay a cv::Mat on every hop (shared, never copied); the codec turns a frame into
// msg::Image (a RoI into msg::RoiFrame) only when it is recorded.
//
// A frame carries its camera: K and T_R_C always, and T_W_C, the camera in the world at the frame's time, once a
// source or the camera_pose plugin has stamped it (camera.has_t_w_c()). A stage that needs the camera reads it from
// the frame, never from a separate camera_info or robot_pose wire.

#include <pushflow/messages.pb.h>
#include <pushflow/port_type.h>

#include <opencv2/core.hpp>

namespace pushflow {

struct ImageFrame {
  cv::Mat pixels;          // RGB8 (CV_8UC3) unless a port's doc says otherwise
  msg::CameraInfo camera;  // intrinsics at this image's resolution, T_R_C and (when known) T_W_C
};

// A Region of Interest of a camera frame, as one message: where it lies, whether there is one, and the crop.
//   geometry  image pixel = (x0, y0) + RoI pixel * scale, pixel-centre coordinates (roi/roi_geometry.h); valid with
//             a status, or valid = false with the reason there is no RoI; header.stamp_ns is the frame's
//   crop      the size x size crop of a valid RoI (empty when invalid); crop.camera is the full frame's camera
//             (K unchanged, T_R_C, T_W_C), also for an invalid RoI, so that every consumer has the frame's camera
struct RoiFrame {
  msg::Roi geometry;
  ImageFrame crop;
};

template <>
struct PortTraits<ImageFrame> {
  static std::string name() { return "pushflow.ImageFrame"; }
  static bool encode(const ImageFrame& v, std::string* bytes);
  static bool decode(const std::string& bytes, ImageFrame* v);
};

template <>
struct PortTraits<RoiFrame> {
  static std::string name() { return "pushflow.RoiFrame"; }
  static bool encode(const RoiFrame& v, std::string* bytes);
  static bool decode(const std::string& bytes, RoiFrame* v);
};

}  // namespace pushflow
