#include "overlay_drawing.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace pushflow::pose_overlay {
namespace {

constexpr int kShift = 4;  // cv drawing calls take points in 1/16 pixel
constexpr double kSubPixel = 1 << kShift;

cv::Point fixed_point(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kSubPixel)), static_cast<int>(std::lround(p.y() * kSubPixel))};
}

double font_scale(const cv::Mat& bgr) { return std::clamp(bgr.rows / 660.0, 0.35, 1.4); }
int text_height(const cv::Mat& bgr) { return static_cast<int>(std::lround(24 * font_scale(bgr))); }

}  // namespace

bool clip_segment(Eigen::Vector2d* a, Eigen::Vector2d* b, double x_min, double y_min, double x_max, double y_max) {
  const Eigen::Vector2d d = *b - *a;
  double t0 = 0, t1 = 1;
  // Each boundary as p t <= q along a + t d.
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a->x() - x_min, x_max - a->x(), a->y() - y_min, y_max - a->y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;  // parallel to this boundary and outside it
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d start = *a;
  *a = start + t0 * d;
  *b = start + t1 * d;
  return true;
}

bool draw_segment_3d(cv::Mat& bgr, const Eigen::Vector3d& p_C, const Eigen::Vector3d& q_C,
                     const camera::PinholeCamera& camera, const cv::Scalar& colour, int thickness) {
  Eigen::Vector3d p = p_C, q = q_C;
  if (p.z() < kNearPlaneM && q.z() < kNearPlaneM) return false;
  if (p.z() < kNearPlaneM) p = q + (p - q) * ((q.z() - kNearPlaneM) / (q.z() - p.z()));
  if (q.z() < kNearPlaneM) q = p + (q - p) * ((p.z() - kNearPlaneM) / (p.z() - q.z()));
  Eigen::Vector2d a = camera.project(p), b = camera.project(q);
  const double margin = 2.0 * thickness + 2.0;
  if (!a.allFinite() || !b.allFinite() ||
      !clip_segment(&a, &b, -margin, -margin, bgr.cols - 1 + margin, bgr.rows - 1 + margin)) {
    return false;
  }
  cv::line(bgr, fixed_point(a), fixed_point(b), colour, thickness, cv::LINE_AA, kShift);
  return true;
}

int draw_box_wireframe(cv::Mat& bgr, const std::array<Eigen::Vector3d, 8>& corners_C,
                       const camera::PinholeCamera& camera, const cv::Scalar& colour, int thickness) {
  int drawn = 0;
  for (int k = 0; k < 8; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const int other = k | (1 << axis);  // each edge once: from the corner with the bit clear
      if (other == k) continue;
      drawn += draw_segment_3d(bgr, corners_C[k], corners_C[other], camera, colour, thickness) ? 1 : 0;
    }
  }
  return drawn;
}

void draw_axes(cv::Mat& bgr, const Eigen::Isometry3d& T_C_O, double length_m,
               const camera::PinholeCamera& camera, int thickness) {
  const Eigen::Vector3d origin = T_C_O.translation();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d tip = T_C_O * (length_m * Eigen::Vector3d::Unit(axis));
    draw_segment_3d(bgr, origin, tip, camera, kAxisColours[axis], thickness);
  }
}

void draw_roi_square(cv::Mat& bgr, const roi::RoiGeometry& roi, const cv::Scalar& colour, int thickness) {
  // The line's centre runs half a pixel inside the outer edge, so the outline lies on the RoI's own border pixels.
  const double left = roi.left_edge() + 0.5, top = roi.top_edge() + 0.5, side = roi.side_px() - 1.0;
  const Eigen::Vector2d c[4] = {{left, top}, {left + side, top}, {left + side, top + side}, {left, top + side}};
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector2d a = c[i], b = c[(i + 1) % 4];
    const double margin = 2.0 * thickness;
    if (clip_segment(&a, &b, -margin, -margin, bgr.cols - 1 + margin, bgr.rows - 1 + margin)) {
      cv::line(bgr, fixed_point(a), fixed_point(b), colour, thickness, cv::LINE_8, kShift);
    }
  }
}

cv::Mat crop_square(const cv::Mat& image, const roi::RoiGeometry& roi, int side_px) {
  // The centre of inset pixel q lies at image coordinate left_edge + (q + 0.5) s, s = side / side_px; left_edge is
  // itself a pixel-centre coordinate (x0 - scale / 2), as warpAffine's are.
  const double s = roi.side_px() / side_px;
  const cv::Matx23d inset_to_image(s, 0, roi.left_edge() + 0.5 * s, 0, s, roi.top_edge() + 0.5 * s);
  cv::Mat inset;
  cv::warpAffine(image, inset, inset_to_image, cv::Size(side_px, side_px), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return inset;
}

void paste_inset(cv::Mat& bgr, const cv::Mat& inset, const cv::Scalar& frame_colour, const std::string& label) {
  const int margin = 8, label_h = text_height(bgr);
  const int x = bgr.cols - inset.cols - margin, y = margin + label_h;
  if (x < margin || y + inset.rows + margin > bgr.rows) return;
  inset.copyTo(bgr(cv::Rect(x, y, inset.cols, inset.rows)));
  cv::rectangle(bgr, cv::Rect(x - 1, y - 1, inset.cols + 2, inset.rows + 2), frame_colour, 1);
  cv::putText(bgr, label, cv::Point(x, y - 5), cv::FONT_HERSHEY_SIMPLEX, font_scale(bgr), frame_colour, 1,
              cv::LINE_AA);
}

void draw_legend(cv::Mat& bgr, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  const double scale = font_scale(bgr);
  const int line_h = text_height(bgr), swatch_w = 3 * line_h / 2, pad = 6;
  int text_w = 0;
  for (const LegendEntry& e : entries) {
    int baseline = 0;
    text_w = std::max(text_w, cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width);
  }
  const cv::Rect box(8, 8, pad * 3 + swatch_w + text_w, pad * 2 + line_h * static_cast<int>(entries.size()));
  if (box.br().x > bgr.cols || box.br().y > bgr.rows) return;
  cv::Mat region = bgr(box);
  region.convertTo(region, -1, 0.35);  // darken what is behind, so the text reads on any background
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const int mid_y = box.y + pad + line_h * static_cast<int>(i) + line_h / 2;
    const int n = static_cast<int>(e.colours.size());
    for (int c = 0; c < n; ++c) {
      const int x0 = box.x + pad + c * swatch_w / n, x1 = box.x + pad + (c + 1) * swatch_w / n - (n > 1 ? 2 : 0);
      cv::line(bgr, cv::Point(x0, mid_y), cv::Point(x1, mid_y), e.colours[c], 2, cv::LINE_AA);
    }
    cv::putText(bgr, e.label, cv::Point(box.x + 2 * pad + swatch_w, mid_y + line_h / 3), cv::FONT_HERSHEY_SIMPLEX,
                scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
}

void draw_caption(cv::Mat& bgr, const std::string& text) {
  const int band_h = text_height(bgr) + 8;
  if (band_h >= bgr.rows) return;
  cv::Mat band = bgr(cv::Rect(0, bgr.rows - band_h, bgr.cols, band_h));
  band.convertTo(band, -1, 0.35);
  cv::putText(bgr, text, cv::Point(8, bgr.rows - 8 - band_h / 6), cv::FONT_HERSHEY_SIMPLEX, font_scale(bgr),
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace pushflow::pose_overlay
