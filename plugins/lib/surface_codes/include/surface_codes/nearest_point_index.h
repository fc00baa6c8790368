#pragma once
// Exact nearest-neighbour queries over a fixed 3D point set (a kd-tree stored implicitly in one array).

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pushflow::surface_codes {

class NearestPointIndex {
 public:
  // `ids[i]` is what a query returns when points[i] is the nearest; both vectors have the same length.
  NearestPointIndex(std::vector<Eigen::Vector3f> points, std::vector<int> ids);

  // The id of the point nearest to `query` (ties: any of them), or -1 for an empty index.
  int nearest(const Eigen::Vector3f& query) const;
  size_t size() const { return points_.size(); }

 private:
  void build(int begin, int end);
  void search(int begin, int end, const Eigen::Vector3f& query, float* best_distance2, int* best) const;

  // Subtree [begin, end) is split at mid = (begin + end) / 2 along split_axis_[mid].
  std::vector<Eigen::Vector3f> points_;
  std::vector<int> ids_;
  std::vector<uint8_t> split_axis_;
};

}  // namespace pushflow::surface_codes
