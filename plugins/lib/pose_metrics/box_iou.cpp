#include "pose_metrics/box_iou.h"

#include <algorithm>

namespace pushflow::pose_metrics {

double box_iou(const Box2d& a, const Box2d& b) {
  const double w = std::max(0.0, std::min(a.x1, b.x1) - std::max(a.x0, b.x0));
  const double h = std::max(0.0, std::min(a.y1, b.y1) - std::max(a.y0, b.y0));
  const double intersection = w * h;
  const double area_a = std::max(0.0, a.x1 - a.x0) * std::max(0.0, a.y1 - a.y0);
  const double area_b = std::max(0.0, b.x1 - b.x0) * std::max(0.0, b.y1 - b.y0);
  const double union_area = area_a + area_b - intersection;
  return union_area > 0.0 ? intersection / union_area : 0.0;
}

double mean_iou(const std::vector<Box2d>& a, const std::vector<Box2d>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += box_iou(a[i], b[i]);
  return sum / static_cast<double>(n);
}

}  // namespace pushflow::pose_metrics
