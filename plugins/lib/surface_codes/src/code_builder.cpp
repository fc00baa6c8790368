#include "surface_codes/code_builder.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <numeric>

namespace pushflow::surface_codes {
namespace {

Eigen::Vector3d mean_of(const std::vector<Eigen::Vector3f>& points, const uint32_t* indices, size_t count) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < count; ++i) sum += points[indices[i]].cast<double>();
  return sum / static_cast<double>(count);
}

Eigen::Vector3d principal_axis(const std::vector<Eigen::Vector3f>& points, const uint32_t* indices, size_t count) {
  const Eigen::Vector3d mean = mean_of(points, indices, count);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d d = points[indices[i]].cast<double>() - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d axis = solver.eigenvectors().col(2);  // eigenvalues ascend
  // The eigenvector's sign is arbitrary; fix it so the codes do not depend on the solver's choice.
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  if (axis[largest] < 0) axis = -axis;
  return axis;
}

// Median cut along `direction`: the first half / 2 indices get the smaller projections.
void median_cut(const std::vector<Eigen::Vector3f>& points, uint32_t* indices, size_t count,
                const Eigen::Vector3f& direction) {
  auto less = [&](uint32_t a, uint32_t b) {
    const float pa = points[a].dot(direction), pb = points[b].dot(direction);
    return pa < pb || (pa == pb && a < b);
  };
  std::nth_element(indices, indices + count / 2, indices + count, less);
}

}  // namespace

void split_balanced_two_means(const std::vector<Eigen::Vector3f>& points, uint32_t* indices, size_t count,
                              int max_iterations) {
  if (count < 2) return;
  const size_t half = count / 2;
  median_cut(points, indices, count, principal_axis(points, indices, count).cast<float>());

  std::vector<uint32_t> previous_first_half;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Eigen::Vector3d c0 = mean_of(points, indices, half);
    const Eigen::Vector3d c1 = mean_of(points, indices + half, count - half);
    const Eigen::Vector3d direction = c1 - c0;
    if (direction.squaredNorm() == 0) return;  // all points coincide: any balanced cut is as good

    previous_first_half.assign(indices, indices + half);
    std::sort(previous_first_half.begin(), previous_first_half.end());
    median_cut(points, indices, count, direction.cast<float>());
    std::sort(indices, indices + half);
    if (std::equal(indices, indices + half, previous_first_half.begin())) return;  // assignment settled
  }
}

std::vector<uint32_t> assign_surface_codes(const std::vector<Eigen::Vector3f>& points,
                                           const CodeBuildOptions& options) {
  const size_t n = points.size();
  std::vector<uint32_t> indices(n);
  std::iota(indices.begin(), indices.end(), 0u);

  // Segment k of the current level is indices[starts[k], starts[k + 1]); its halves become segments 2k and 2k + 1.
  std::vector<size_t> starts = {0, n};
  for (int level = 0; level < options.levels; ++level) {
    std::vector<size_t> next = {0};
    next.reserve(2 * starts.size());
    for (size_t k = 0; k + 1 < starts.size(); ++k) {
      const size_t begin = starts[k], end = starts[k + 1];
      split_balanced_two_means(points, indices.data() + begin, end - begin, options.max_iterations);
      next.push_back(begin + (end - begin) / 2);
      next.push_back(end);
    }
    starts = std::move(next);
  }

  std::vector<uint32_t> class_of_point(n, 0);
  for (size_t k = 0; k + 1 < starts.size(); ++k) {
    for (size_t i = starts[k]; i < starts[k + 1]; ++i) class_of_point[indices[i]] = static_cast<uint32_t>(k);
  }
  return class_of_point;
}

}  // namespace pushflow::surface_codes
