#include "surface_codes/surface_sampling.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <random>

namespace pushflow::surface_codes {

std::vector<Eigen::Vector3f> sample_surface_points(const TriangleMesh& mesh, int64_t count, uint64_t seed) {
  std::vector<double> cumulative_area;
  cumulative_area.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_m[t[0]];
    total += 0.5 * (mesh.vertices_m[t[1]] - a).cross(mesh.vertices_m[t[2]] - a).norm();
    cumulative_area.push_back(total);
  }
  std::vector<Eigen::Vector3f> points;
  if (count <= 0 || total <= 0) return points;
  points.reserve(static_cast<size_t>(count));

  // std::mt19937_64 is specified bit for bit by the standard; the distributions are not, so they are written out.
  std::mt19937_64 rng(seed);
  auto uniform01 = [&rng]() { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  for (int64_t i = 0; i < count; ++i) {
    const double pick = uniform01() * total;
    size_t t = std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick) - cumulative_area.begin();
    t = std::min(t, mesh.triangles.size() - 1);
    const auto& tri = mesh.triangles[t];
    // Uniform in the triangle: fold the unit square onto the triangle (u + v <= 1).
    double u = uniform01(), v = uniform01();
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Eigen::Vector3d& a = mesh.vertices_m[tri[0]];
    const Eigen::Vector3d p = a + u * (mesh.vertices_m[tri[1]] - a) + v * (mesh.vertices_m[tri[2]] - a);
    points.push_back(p.cast<float>());
  }
  return points;
}

}  // namespace pushflow::surface_codes
