#include "initial_placement.h"

#include "planar_geometry.h"

#include <cmath>

namespace pushflow::sim {
namespace {

Eigen::Vector2d unit(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }

}  // namespace

double nominal_box_yaw(PushedFace face) { return face == PushedFace::kLongFace ? -M_PI / 2 : 0.0; }

double pushed_face_width_m(const BoxConfig& box, PushedFace face) {
  return face == PushedFace::kLongFace ? box.size_m.x() : box.size_m.y();
}

PlanarPlacement place_in_contact(const PushWorldConfig& config, double robot_yaw, double box_yaw_offset,
                                 double lateral_offset_m, double gap_m) {
  PlanarPlacement p;
  p.box_xy = config.episode.box_start_xy_m;
  p.box_yaw = nominal_box_yaw(config.episode.pushed_face) + box_yaw_offset;
  p.robot_yaw = robot_yaw;
  const Eigen::Vector2d push_dir = unit(box_yaw_offset), lateral_dir = unit(box_yaw_offset + M_PI / 2);
  const OrientedRectangle box{p.box_xy, p.box_yaw, config.box.size_m.head<2>() / 2};
  auto robot_at = [&](double s) { return Eigen::Vector2d(p.box_xy - s * push_dir + lateral_offset_m * lateral_dir); };
  auto overlaps = [&](double s) {
    const OrientedRectangle robot{robot_at(s), robot_yaw, {config.robot.length_m / 2, config.robot.width_m / 2}};
    return rectangles_overlap(robot, box);
  };
  // Bisection on the distance behind the box: s_lo overlaps, s_hi is clear.
  double s_lo = 0.0, s_hi = config.robot.length_m + config.robot.width_m + config.box.size_m.head<2>().norm();
  if (!overlaps(s_lo)) {
    s_hi = s_lo;  // already clear at the box centre: cannot happen for offsets within the face, kept safe
  } else {
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (s_lo + s_hi);
      (overlaps(mid) ? s_lo : s_hi) = mid;
    }
  }
  p.robot_xy = robot_at(s_hi + gap_m);
  return p;
}

}  // namespace pushflow::sim
