#include "roi/roi_geometry.h"

#include <cmath>

namespace pushflow::roi {

RoiGeometry RoiGeometry::from_square(double left, double top, double side_px, int size) {
  RoiGeometry g;
  g.size = size;
  g.scale = side_px / size;
  g.x0 = left + 0.5 * g.scale;
  g.y0 = top + 0.5 * g.scale;
  return g;
}

pushflow::Status RoiGeometry::from_msg(const pushflow::msg::Roi& roi, RoiGeometry* geometry) {
  PF_CHECK(roi.valid()) << "RoI is not valid (" << (roi.status().empty() ? "no status" : roi.status()) << ")";
  PF_CHECK(roi.size() > 0) << "RoI has size 0";
  PF_CHECK(std::isfinite(roi.scale()) && roi.scale() > 0) << "RoI scale " << roi.scale() << " is not positive";
  PF_CHECK(std::isfinite(roi.x0()) && std::isfinite(roi.y0())) << "RoI offset is not finite";
  geometry->x0 = roi.x0();
  geometry->y0 = roi.y0();
  geometry->scale = roi.scale();
  geometry->size = static_cast<int>(roi.size());
  return pushflow::Status::Ok();
}

void RoiGeometry::to_msg(pushflow::msg::Roi* roi) const {
  roi->set_x0(x0);
  roi->set_y0(y0);
  roi->set_scale(scale);
  roi->set_size(static_cast<uint32_t>(size));
  roi->set_valid(true);
}

Eigen::Vector2d RoiGeometry::map_cell_centre_in_image(int col, int row, int map_size) const {
  const double stride = static_cast<double>(size) / map_size;
  const double offset = 0.5 * (stride - 1.0);
  return to_image({stride * col + offset, stride * row + offset});
}

}  // namespace pushflow::roi
