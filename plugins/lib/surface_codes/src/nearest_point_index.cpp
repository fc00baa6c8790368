#include "surface_codes/nearest_point_index.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace pushflow::surface_codes {

NearestPointIndex::NearestPointIndex(std::vector<Eigen::Vector3f> points, std::vector<int> ids)
    : points_(std::move(points)), ids_(std::move(ids)), split_axis_(points_.size(), 0) {
  build(0, static_cast<int>(points_.size()));
}

void NearestPointIndex::build(int begin, int end) {
  if (end - begin <= 1) return;
  Eigen::Vector3f lo = points_[begin], hi = points_[begin];
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points_[i]);
    hi = hi.cwiseMax(points_[i]);
  }
  Eigen::Index axis = 0;
  (hi - lo).maxCoeff(&axis);

  // Sort a permutation, then apply it to points and ids together.
  std::vector<int> order(end - begin);
  std::iota(order.begin(), order.end(), begin);
  const int mid_offset = (end - begin) / 2;
  std::nth_element(order.begin(), order.begin() + mid_offset, order.end(),
                   [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
  std::vector<Eigen::Vector3f> points(order.size());
  std::vector<int> ids(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    points[k] = points_[order[k]];
    ids[k] = ids_[order[k]];
  }
  std::copy(points.begin(), points.end(), points_.begin() + begin);
  std::copy(ids.begin(), ids.end(), ids_.begin() + begin);

  const int mid = begin + mid_offset;
  split_axis_[mid] = static_cast<uint8_t>(axis);
  build(begin, mid);
  build(mid + 1, end);
}

void NearestPointIndex::search(int begin, int end, const Eigen::Vector3f& query, float* best_distance2,
                               int* best) const {
  if (begin >= end) return;
  const int mid = begin + (end - begin) / 2;
  const float distance2 = (points_[mid] - query).squaredNorm();
  if (distance2 < *best_distance2) {
    *best_distance2 = distance2;
    *best = mid;
  }
  const int axis = split_axis_[mid];
  const float offset = query[axis] - points_[mid][axis];
  // Nearer side first; the far side only if the splitting plane is closer than the best found.
  if (offset < 0) {
    search(begin, mid, query, best_distance2, best);
    if (offset * offset < *best_distance2) search(mid + 1, end, query, best_distance2, best);
  } else {
    search(mid + 1, end, query, best_distance2, best);
    if (offset * offset < *best_distance2) search(begin, mid, query, best_distance2, best);
  }
}

int NearestPointIndex::nearest(const Eigen::Vector3f& query) const {
  if (points_.empty()) return -1;
  float best_distance2 = std::numeric_limits<float>::infinity();
  int best = -1;
  search(0, static_cast<int>(points_.size()), query, &best_distance2, &best);
  return ids_[best];
}

}  // namespace pushflow::surface_codes
