#include "content_faults.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

namespace pushflow::fault_injector {

ImageFrame black_frame(const ImageFrame& in) {
  ImageFrame out;
  out.camera = in.camera;
  out.pixels = cv::Mat::zeros(in.pixels.size(), in.pixels.type());
  return out;
}

ImageFrame noise_blocks(const ImageFrame& in, int blocks, double ratio, Rng& rng) {
  ImageFrame out;
  out.camera = in.camera;
  out.pixels = in.pixels.clone();
  if (out.pixels.empty()) return out;
  const int side = std::max(1, static_cast<int>(ratio * std::min(out.pixels.cols, out.pixels.rows)));
  const int w = std::min(side, out.pixels.cols), h = std::min(side, out.pixels.rows);
  const bool is_float = out.pixels.depth() == CV_32F || out.pixels.depth() == CV_64F;
  cv::RNG noise(rng.next());
  for (int b = 0; b < blocks; ++b) {
    const int x = static_cast<int>(rng.uniform() * (out.pixels.cols - w + 1));
    const int y = static_cast<int>(rng.uniform() * (out.pixels.rows - h + 1));
    cv::Mat roi = out.pixels(cv::Rect(x, y, w, h));
    if (is_float) noise.fill(roi, cv::RNG::UNIFORM, 0.0, 1.0);
    else noise.fill(roi, cv::RNG::UNIFORM, 0, 256);
  }
  return out;
}

msg::Pose nan_pose(const msg::Pose& in, Rng& rng) {
  msg::Pose out = in;
  const double nan = std::nan("");
  switch (static_cast<int>(rng.uniform() * 7)) {
    case 0: out.mutable_position()->set_x(nan); break;
    case 1: out.mutable_position()->set_y(nan); break;
    case 2: out.mutable_position()->set_z(nan); break;
    case 3: out.mutable_orientation()->set_w(nan); break;
    case 4: out.mutable_orientation()->set_x(nan); break;
    case 5: out.mutable_orientation()->set_y(nan); break;
    default: out.mutable_orientation()->set_z(nan); break;
  }
  return out;
}

msg::Pose non_unit_quaternion(const msg::Pose& in, Rng& rng) {
  msg::Pose out = in;
  const double grow = 1.2 + 0.8 * rng.uniform();
  const double scale = rng.chance(0.5) ? grow : 1.0 / grow;
  msg::Quaternion* q = out.mutable_orientation();
  q->set_w(q->w() * scale);
  q->set_x(q->x() * scale);
  q->set_y(q->y() * scale);
  q->set_z(q->z() * scale);
  return out;
}

}  // namespace pushflow::fault_injector
