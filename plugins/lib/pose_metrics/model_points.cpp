#include "pose_metrics/model_points.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

namespace pushflow::pose_metrics {

std::vector<Eigen::Vector3d> sample_surface_points(const PlyModel& model, int count, uint64_t seed) {
  if (model.triangles.empty() || count <= 0) return model.vertices;
  std::vector<double> cumulative_area;
  cumulative_area.reserve(model.triangles.size());
  double total = 0.0;
  for (const auto& t : model.triangles) {
    const Eigen::Vector3d& a = model.vertices[t[0]];
    total += 0.5 * (model.vertices[t[1]] - a).cross(model.vertices[t[2]] - a).norm();
    cumulative_area.push_back(total);
  }
  if (!(total > 0.0)) return model.vertices;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double pick = unit(rng) * total;
    const std::size_t k = std::min<std::size_t>(
        std::lower_bound(cumulative_area.begin(), cumulative_area.end(), pick) - cumulative_area.begin(),
        model.triangles.size() - 1);
    const auto& t = model.triangles[k];
    // Uniform in the triangle: reflect (r1, r2) into the lower half of the unit square.
    double r1 = unit(rng), r2 = unit(rng);
    if (r1 + r2 > 1.0) {
      r1 = 1.0 - r1;
      r2 = 1.0 - r2;
    }
    const Eigen::Vector3d& a = model.vertices[t[0]];
    points.push_back(a + r1 * (model.vertices[t[1]] - a) + r2 * (model.vertices[t[2]] - a));
  }
  return points;
}

double model_diameter(const PlyModel& model) {
  double best_sq = 0.0;
  const auto& v = model.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (std::size_t j = i + 1; j < v.size(); ++j) best_sq = std::max(best_sq, (v[i] - v[j]).squaredNorm());
  }
  return std::sqrt(best_sq);
}

Status load_model_points_m(const std::string& ply_path, int count, std::vector<Eigen::Vector3d>* points_m,
                           double* diameter_m) {
  PlyModel model;
  PF_RETURN_IF_ERROR(read_ply(ply_path, &model));
  *points_m = sample_surface_points(model, count);
  for (Eigen::Vector3d& p : *points_m) p *= 1e-3;
  *diameter_m = 1e-3 * model_diameter(model);
  PF_CHECK(*diameter_m > 0.0) << "'" << ply_path << "': the model has zero extent";
  return Status::Ok();
}

}  // namespace pushflow::pose_metrics
