#include "planar_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushflow::sim {
namespace {

Eigen::Vector2d unit(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }

// Half-length of a rectangle's projection onto `axis`.
double projected_radius(const OrientedRectangle& r, const Eigen::Vector2d& axis) {
  return r.half_size.x() * std::abs(unit(r.yaw).dot(axis)) + r.half_size.y() * std::abs(unit(r.yaw + M_PI / 2).dot(axis));
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

std::array<Eigen::Vector2d, 4> OrientedRectangle::corners() const {
  const Eigen::Vector2d ex = half_size.x() * unit(yaw), ey = half_size.y() * unit(yaw + M_PI / 2);
  return {centre - ex - ey, centre + ex - ey, centre + ex + ey, centre - ex + ey};
}

bool rectangles_overlap(const OrientedRectangle& a, const OrientedRectangle& b) {
  const Eigen::Vector2d delta = b.centre - a.centre;
  for (double axis_yaw : {a.yaw, a.yaw + M_PI / 2, b.yaw, b.yaw + M_PI / 2}) {
    const Eigen::Vector2d axis = unit(axis_yaw);
    if (std::abs(delta.dot(axis)) > projected_radius(a, axis) + projected_radius(b, axis)) return false;
  }
  return true;
}

double rectangle_distance(const OrientedRectangle& a, const OrientedRectangle& b) {
  if (rectangles_overlap(a, b)) return 0.0;
  // Separated convex polygons: the closest pair involves a corner of one and an edge of the other.
  const auto ca = a.corners(), cb = b.corners();
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, point_segment_distance(ca[i], cb[j], cb[(j + 1) % 4]));
      best = std::min(best, point_segment_distance(cb[i], ca[j], ca[(j + 1) % 4]));
    }
  }
  return best;
}

}  // namespace pushflow::sim
