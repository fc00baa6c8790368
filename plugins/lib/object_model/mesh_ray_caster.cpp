#include "object_model/mesh_ray_caster.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pushflow::object_model {
namespace {

// Slab test: does the ray meet the axis-aligned box at some t >= 0?
bool ray_meets_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& lo,
                   const Eigen::Vector3d& hi) {
  double t_near = 0, t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (direction[a] == 0) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - origin[a]) / direction[a], t1 = (hi[a] - origin[a]) / direction[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  return true;
}

}  // namespace

MeshRayCaster::MeshRayCaster(TriangleMesh mesh_O) : mesh_(std::move(mesh_O)) {
  if (mesh_.vertices_m.empty()) return;
  // A small margin keeps rays that graze a face from being culled by rounding.
  box_min_ = mesh_.min_corner_m().array() - 1e-6;
  box_max_ = mesh_.max_corner_m().array() + 1e-6;
}

double MeshRayCaster::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  if (mesh_.vertices_m.empty() || !ray_meets_box(origin, direction, box_min_, box_max_)) return -1;
  double best = std::numeric_limits<double>::infinity();
  // Moller-Trumbore.
  for (const auto& t : mesh_.triangles) {
    const Eigen::Vector3d& a = mesh_.vertices_m[t[0]];
    const Eigen::Vector3d e1 = mesh_.vertices_m[t[1]] - a, e2 = mesh_.vertices_m[t[2]] - a;
    const Eigen::Vector3d p = direction.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-14) continue;  // ray parallel to the triangle
    const double inv_det = 1.0 / det;
    const Eigen::Vector3d s = origin - a;
    const double u = s.dot(p) * inv_det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = direction.dot(q) * inv_det;
    if (v < 0 || u + v > 1) continue;
    const double distance = e2.dot(q) * inv_det;
    if (distance > 0 && distance < best) best = distance;
  }
  return std::isfinite(best) ? best : -1;
}

}  // namespace pushflow::object_model
