#include "gt_annotation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace pushflow::bop {
namespace {

// Keeps the part of a convex polygon where signed_distance(p) >= 0 (one Sutherland-Hodgman step).
template <class Point, class Distance>
std::vector<Point> clip_polygon(const std::vector<Point>& polygon, Distance signed_distance) {
  std::vector<Point> kept;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % n];
    const double da = signed_distance(a), db = signed_distance(b);
    if (da >= 0) kept.push_back(a);
    if ((da >= 0) != (db >= 0)) kept.push_back(a + (b - a) * (da / (da - db)));
  }
  return kept;
}

}  // namespace

cv::Mat rasterize_silhouette(const object_model::TriangleMesh& mesh, const Eigen::Isometry3d& T_C_O,
                             const camera::PinholeCamera& K) {
  const int canvas_w = 3 * K.width, canvas_h = 3 * K.height;
  cv::Mat canvas = cv::Mat::zeros(canvas_h, canvas_w, CV_8UC1);

  std::vector<Eigen::Vector3d> in_camera(mesh.vertices_m.size());
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) in_camera[i] = T_C_O * mesh.vertices_m[i];

  // A near plane a millionth of the model's depth range in front of the camera keeps the projection finite.
  double max_depth = 0.0;
  for (const Eigen::Vector3d& p : in_camera) max_depth = std::max(max_depth, p.z());
  if (max_depth <= 0.0) return canvas;
  const double near_z = 1e-6 * max_depth;

  // Canvas pixels are filled with 4 bits of sub-pixel precision; clipping the projected polygon to (a margin
  // around) the canvas keeps the fixed-point coordinates in range however close the model is.
  constexpr int kShiftBits = 4;
  constexpr double kSubpixels = 1 << kShiftBits;
  const double margin = 2.0;
  for (const auto& triangle : mesh.triangles) {
    std::vector<Eigen::Vector3d> polygon = {in_camera[triangle[0]], in_camera[triangle[1]], in_camera[triangle[2]]};
    polygon = clip_polygon(polygon, [&](const Eigen::Vector3d& p) { return p.z() - near_z; });
    if (polygon.size() < 3) continue;

    std::vector<Eigen::Vector2d> projected;
    for (const Eigen::Vector3d& p : polygon) {
      projected.emplace_back(K.fx * p.x() / p.z() + K.cx + K.width, K.fy * p.y() / p.z() + K.cy + K.height);
    }
    projected = clip_polygon(projected, [&](const Eigen::Vector2d& q) { return q.x() + margin; });
    projected = clip_polygon(projected, [&](const Eigen::Vector2d& q) { return canvas_w - 1 + margin - q.x(); });
    projected = clip_polygon(projected, [&](const Eigen::Vector2d& q) { return q.y() + margin; });
    projected = clip_polygon(projected, [&](const Eigen::Vector2d& q) { return canvas_h - 1 + margin - q.y(); });
    if (projected.size() < 3) continue;

    std::vector<cv::Point> fixed_point;
    for (const Eigen::Vector2d& q : projected) {
      fixed_point.emplace_back(cvRound(q.x() * kSubpixels), cvRound(q.y() * kSubpixels));
    }
    cv::fillConvexPoly(canvas, fixed_point, cv::Scalar(255), cv::LINE_8, kShiftBits);
  }
  return canvas;
}

std::array<int, 4> bop_bbox_of(const cv::Mat& mask, cv::Point offset) {
  std::vector<cv::Point> nonzero;
  cv::findNonZero(mask, nonzero);
  if (nonzero.empty()) return {-1, -1, -1, -1};
  const cv::Rect r = cv::boundingRect(nonzero);
  // boundingRect's width is x_max - x_min + 1; BOP's is x_max - x_min.
  return {r.x - offset.x, r.y - offset.y, r.width - 1, r.height - 1};
}

GtInfo compute_gt_info(const cv::Mat& silhouette_canvas, const cv::Mat& visible_mask, const cv::Mat& depth,
                       cv::Mat* full_mask) {
  const int width = visible_mask.cols, height = visible_mask.rows;
  const cv::Rect image_in_canvas(width, height, width, height);

  cv::Mat canvas = silhouette_canvas.clone();
  cv::Mat visible = visible_mask > 0;
  cv::Mat inside = canvas(image_in_canvas);
  inside.setTo(cv::Scalar(255), visible);

  GtInfo info;
  info.px_count_all = cv::countNonZero(canvas);
  info.px_count_visib = cv::countNonZero(visible);
  if (depth.empty()) {
    info.px_count_valid = cv::countNonZero(inside);
  } else {
    cv::Mat valid = depth > 0;
    info.px_count_valid = cv::countNonZero(valid & inside);
  }
  info.visib_fract =
      info.px_count_all > 0 ? static_cast<double>(info.px_count_visib) / static_cast<double>(info.px_count_all) : 0.0;
  if (info.px_count_visib > 0) {
    info.bbox_obj = bop_bbox_of(canvas, {width, height});
    info.bbox_visib = bop_bbox_of(visible);
  }
  if (full_mask) *full_mask = inside.clone();
  return info;
}

}  // namespace pushflow::bop
