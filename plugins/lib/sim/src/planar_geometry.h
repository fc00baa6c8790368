#pragma once
// Oriented rectangles in the floor plane: the robot's footprint and the box's. Used to place the robot against
// the box and to measure the gap between them (MuJoCo 2.2's box-box test reports false penetrations when given
// a contact margin, so the gap is measured here instead).

#include <Eigen/Core>

#include <array>

namespace pushflow::sim {

struct OrientedRectangle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double yaw = 0;
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  // along its own x and y
  std::array<Eigen::Vector2d, 4> corners() const;
};

// True when the rectangles overlap (separating-axis test).
bool rectangles_overlap(const OrientedRectangle& a, const OrientedRectangle& b);

// Shortest distance between the rectangles' outlines; 0 when they overlap.
double rectangle_distance(const OrientedRectangle& a, const OrientedRectangle& b);

}  // namespace pushflow::sim
