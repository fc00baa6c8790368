#include "surface_codes/code_map_renderer.h"

#include "surface_codes/code_map.h"

#include <limits>

namespace pushflow::surface_codes {
namespace {

NearestPointIndex index_of_class_points(const CodeBook& book) {
  std::vector<Eigen::Vector3f> points;
  std::vector<int> ids;
  for (uint32_t c = 0; c < book.num_classes(); ++c) {
    if (!book.has_point(c)) continue;  // empty classes have no point to be near to
    points.push_back(book.point_m(c));
    ids.push_back(static_cast<int>(c));
  }
  return NearestPointIndex(std::move(points), std::move(ids));
}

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

CodeMapRenderer::CodeMapRenderer(TriangleMesh mesh_O, const CodeBook& book)
    : mesh_(std::move(mesh_O)), index_(index_of_class_points(book)) {
  // A small margin keeps rays that graze a face from being culled by rounding.
  box_min_ = mesh_.min_corner_m().array() - 1e-6;
  box_max_ = mesh_.max_corner_m().array() + 1e-6;
}

double CodeMapRenderer::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  if (!ray_meets_box(origin, direction, box_min_, box_max_)) return -1;
  double best = std::numeric_limits<double>::infinity();
  // Moller-Trumbore, both faces count (the mesh's winding is not trusted).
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

RenderedCodeMap CodeMapRenderer::render(const Eigen::Isometry3d& T_C_O, const PinholeCamera& camera,
                                        const RoiGeometry& roi, int map_size) const {
  RenderedCodeMap out;
  out.class_map = cv::Mat(map_size, map_size, CV_32SC1, cv::Scalar(kNoClass));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.surface_points_m = cv::Mat(map_size, map_size, CV_32FC3, cv::Scalar(nan, nan, nan));

  const Eigen::Isometry3d T_O_C = T_C_O.inverse();
  const Eigen::Vector3d origin_O = T_O_C.translation();
  for (int row = 0; row < map_size; ++row) {
    for (int col = 0; col < map_size; ++col) {
      const Eigen::Vector3d direction_O = T_O_C.linear() * camera.ray(roi.map_cell_centre_in_image(col, row, map_size));
      const double distance = first_hit(origin_O, direction_O);
      if (distance < 0) continue;
      const Eigen::Vector3f hit = (origin_O + distance * direction_O).cast<float>();
      out.class_map.at<int>(row, col) = class_of(hit);
      out.surface_points_m.at<cv::Vec3f>(row, col) = cv::Vec3f(hit.x(), hit.y(), hit.z());
    }
  }
  return out;
}

}  // namespace pushflow::surface_codes
