#pragma once
// Where robot and box start a trial: the box at the start point, the robot behind the pushed face, touching it.

#include <sim/world_config.h>

#include <Eigen/Core>

namespace pushflow::sim {

struct PlanarPlacement {
  Eigen::Vector2d robot_xy, box_xy;
  double robot_yaw = 0, box_yaw = 0;
};

// Nominal box yaw for which the pushed face squarely faces a robot that heads along +x_W.
double nominal_box_yaw(PushedFace face);
// Width of the pushed face (the span the lateral offset is measured along).
double pushed_face_width_m(const BoxConfig& box, PushedFace face);

// Puts the robot (heading robot_yaw) behind the box (yaw nominal + box_yaw_offset) along the box's push direction,
// with its centre offset by lateral_offset_m along the face, as close as it can be without overlap, plus gap_m.
PlanarPlacement place_in_contact(const PushWorldConfig& config, double robot_yaw, double box_yaw_offset,
                                 double lateral_offset_m, double gap_m);

}  // namespace pushflow::sim
