#include "roi/roi_projection.h"

#include <algorithm>
#include <vector>

namespace pushflow::roi {

ProjectedBox project_box(const std::array<Eigen::Vector3d, 8>& corners_C, const camera::PinholeCamera& camera,
                         double near_plane_m) {
  std::vector<Eigen::Vector3d> front;
  front.reserve(20);
  for (const Eigen::Vector3d& c : corners_C) {
    if (c.z() >= near_plane_m) front.push_back(c);
  }
  const bool all_in_front = front.size() == corners_C.size();
  // Edges join corners that differ in one bit; an edge with one end on each side crosses the near plane once.
  for (int k = 0; k < 8; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const int other = k | (1 << axis);
      if (other == k) continue;
      const Eigen::Vector3d& a = corners_C[k];
      const Eigen::Vector3d& b = corners_C[other];
      if ((a.z() >= near_plane_m) == (b.z() >= near_plane_m)) continue;
      const double t = (near_plane_m - a.z()) / (b.z() - a.z());
      front.push_back(a + t * (b - a));
    }
  }

  ProjectedBox result;
  if (front.empty()) return result;
  result.visibility = all_in_front ? Visibility::kInFront : Visibility::kClippedAtNearPlane;
  const Eigen::Vector2d first = camera.project(front.front());
  result.box = {first.x(), first.y(), first.x(), first.y()};
  for (const Eigen::Vector3d& p : front) {
    const Eigen::Vector2d uv = camera.project(p);
    result.box.u_min = std::min(result.box.u_min, uv.x());
    result.box.v_min = std::min(result.box.v_min, uv.y());
    result.box.u_max = std::max(result.box.u_max, uv.x());
    result.box.v_max = std::max(result.box.v_max, uv.y());
  }
  return result;
}

RoiGeometry square_and_pad(const ImageBox& box, double pad_ratio, int size) {
  const double side_px = std::max(1.0, std::max(box.width(), box.height()) * pad_ratio);
  const double centre_u = 0.5 * (box.u_min + box.u_max);
  const double centre_v = 0.5 * (box.v_min + box.v_max);
  return RoiGeometry::from_square(centre_u - 0.5 * side_px, centre_v - 0.5 * side_px, side_px, size);
}

bool overlaps_image(const ImageBox& box, int width, int height) {
  return box.u_max >= -0.5 && box.u_min <= width - 0.5 && box.v_max >= -0.5 && box.v_min <= height - 0.5;
}

}  // namespace pushflow::roi
