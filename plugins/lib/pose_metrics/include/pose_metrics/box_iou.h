#pragma once
// Intersection over Union of axis-aligned image boxes, and its mean (mIoU, thesis section 4.2).

#include <vector>

namespace pushflow::pose_metrics {

struct Box2d {
  double x0 = 0.0, y0 = 0.0;  // top-left corner, pixels
  double x1 = 0.0, y1 = 0.0;  // bottom-right corner; x1 >= x0 and y1 >= y0 for a proper box
};

// In [0, 1]. Disjoint boxes give 0: the overlap is clamped at zero on each axis separately (a product of two
// negative overlaps would otherwise come out positive). Two empty boxes give 0.
double box_iou(const Box2d& a, const Box2d& b);

// Mean IoU over pairs (a[i], b[i]); 0 for empty lists. Sizes must match (the shorter one is used).
double mean_iou(const std::vector<Box2d>& a, const std::vector<Box2d>& b);

}  // namespace pushflow::pose_metrics
