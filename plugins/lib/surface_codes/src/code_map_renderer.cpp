#include "surface_codes/code_map_renderer.h"

#include "surface_codes/code_map.h"

#include <limits>
#include <utility>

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

}  // namespace

CodeMapRenderer::CodeMapRenderer(TriangleMesh mesh_O, const CodeBook& book)
    : rays_(std::move(mesh_O)), index_(index_of_class_points(book)) {}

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
      const double distance = rays_.first_hit(origin_O, direction_O);
      if (distance < 0) continue;
      const Eigen::Vector3f hit = (origin_O + distance * direction_O).cast<float>();
      out.class_map.at<int>(row, col) = class_of(hit);
      out.surface_points_m.at<cv::Vec3f>(row, col) = cv::Vec3f(hit.x(), hit.y(), hit.z());
    }
  }
  return out;
}

}  // namespace pushflow::surface_codes
