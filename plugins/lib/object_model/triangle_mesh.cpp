#include "object_model/triangle_mesh.h"

#include <Eigen/Geometry>

namespace pushflow::object_model {

Eigen::Vector3d TriangleMesh::min_corner_m() const {
  Eigen::Vector3d lo = vertices_m.front();
  for (const Eigen::Vector3d& v : vertices_m) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::max_corner_m() const {
  Eigen::Vector3d hi = vertices_m.front();
  for (const Eigen::Vector3d& v : vertices_m) hi = hi.cwiseMax(v);
  return hi;
}

std::array<Eigen::Vector3d, 8> TriangleMesh::bounding_box_corners_m() const {
  const Eigen::Vector3d lo = min_corner_m(), hi = max_corner_m();
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    corners[k] = Eigen::Vector3d((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
  }
  return corners;
}

double TriangleMesh::surface_area_m2() const {
  double area = 0;
  for (const auto& t : triangles) {
    area += 0.5 * (vertices_m[t[1]] - vertices_m[t[0]]).cross(vertices_m[t[2]] - vertices_m[t[0]]).norm();
  }
  return area;
}

}  // namespace pushflow::object_model
