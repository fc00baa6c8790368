#pragma once
// Synthetic 2D-3D correspondences of a box seen by a pinhole camera, for tests and benchmarks: points sampled on the
// faces the camera sees, projected with Gaussian pixel noise, mixed with outliers (a random pixel inside the
// object's image region paired with a random model point, the typical mistake of a dense-correspondence network).

#include "pnp_solver/correspondence_set.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pushflow::pnp_solver {

struct SyntheticSceneSpec {
  int num_points = 2000;
  double outlier_ratio = 0.3;
  double noise_px = 1.0;                                // standard deviation per image axis
  double min_distance_m = 1.0, max_distance_m = 3.0;    // camera to box centre
  double min_elevation_rad = 0.1, max_elevation_rad = 0.7;  // camera above the box's horizontal plane
  Eigen::Vector3d box_size_m{0.49, 0.33, 0.365};
  PinholeCamera camera{260.8335, 260.8335, 320.0, 180.0};
  int width_px = 640, height_px = 360;
};

struct SyntheticScene {
  CorrespondenceSet points;
  std::vector<bool> is_outlier;
  Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();
};

// A camera at a random azimuth, elevation and distance from the box, looking at a point near its centre.
inline Eigen::Isometry3d random_box_view(const SyntheticSceneSpec& spec, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double distance = spec.min_distance_m + (spec.max_distance_m - spec.min_distance_m) * unit(rng);
  const double azimuth = 2.0 * M_PI * unit(rng);
  const double elevation = spec.min_elevation_rad + (spec.max_elevation_rad - spec.min_elevation_rad) * unit(rng);
  const Eigen::Vector3d position_O(distance * std::cos(elevation) * std::cos(azimuth),
                                   distance * std::cos(elevation) * std::sin(azimuth), distance * std::sin(elevation));
  const Eigen::Vector3d target_O = 0.05 * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
  const Eigen::Vector3d forward = (target_O - position_O).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Isometry3d T_O_C = Eigen::Isometry3d::Identity();
  T_O_C.linear() << right, down, forward;
  T_O_C.translation() = position_O;
  return T_O_C.inverse();
}

inline SyntheticScene make_box_scene(const SyntheticSceneSpec& spec, const Eigen::Isometry3d& T_C_O,
                                     std::mt19937_64& rng) {
  SyntheticScene scene;
  scene.T_C_O = T_C_O;
  const Eigen::Vector3d half = spec.box_size_m / 2.0;
  const Eigen::Vector3d camera_in_O = T_C_O.inverse().translation();
  // Faces: axis a, side s; visible when the camera is on the outer side of the face plane.
  struct Face { int axis; double side; double area; };
  std::vector<Face> visible;
  double total_area = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      if (side * camera_in_O(axis) <= half(axis)) continue;
      const double area = 4.0 * half((axis + 1) % 3) * half((axis + 2) % 3);
      visible.push_back({axis, side, area});
      total_area += area;
    }
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, spec.noise_px);
  auto sample_surface = [&]() {
    double pick = unit(rng) * total_area;
    const Face* face = &visible.back();
    for (const Face& f : visible) {
      if (pick < f.area) { face = &f; break; }
      pick -= f.area;
    }
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p(k) = (2.0 * unit(rng) - 1.0) * half(k);
    p(face->axis) = face->side * half(face->axis);
    return p;
  };
  auto project = [&](const Eigen::Vector3d& p_O) {
    const Eigen::Vector3d p = T_C_O * p_O;
    return Eigen::Vector2d(spec.camera.fx * p.x() / p.z() + spec.camera.cx, spec.camera.fy * p.y() / p.z() + spec.camera.cy);
  };

  // The image region of the object, for placing outliers.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(), (c & 4 ? 1 : -1) * half.z());
    const Eigen::Vector2d px = project(corner);
    lo = lo.cwiseMin(px);
    hi = hi.cwiseMax(px);
  }
  scene.points.reserve(spec.num_points);
  for (int i = 0; i < spec.num_points; ++i) {
    const bool outlier = unit(rng) < spec.outlier_ratio;
    const Eigen::Vector3d p_O = sample_surface();
    Eigen::Vector2d px;
    if (outlier) {
      px = lo + Eigen::Vector2d(unit(rng), unit(rng)).cwiseProduct(hi - lo);
    } else {
      px = project(p_O) + Eigen::Vector2d(noise(rng), noise(rng));
    }
    scene.points.add(px.x(), px.y(), p_O.x(), p_O.y(), p_O.z());
    scene.is_outlier.push_back(outlier);
  }
  return scene;
}

// Rotation angle between two poses, degrees.
inline double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d dR = a.linear().transpose() * b.linear();
  return std::acos(std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

inline double translation_error_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace pushflow::pnp_solver
