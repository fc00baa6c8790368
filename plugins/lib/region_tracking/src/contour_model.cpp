#include "region_tracking/contour_model.h"

#include "object_model/mesh_ray_caster.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <utility>

namespace pushflow::region_tracking {
namespace {

constexpr char kMagic[8] = {'P', 'F', 'C', 'N', 'T', 'R', '0', '1'};

// The silhouette of one view: mask (CV_8UC1, 255 on the object) and the ray parameter of each pixel's hit, which is
// the hit's depth z_C since the rays have z = 1.
struct Silhouette {
  cv::Mat mask;
  cv::Mat depth;  // CV_64FC1
};

Silhouette cast_silhouette(const object_model::MeshRayCaster& rays, const Eigen::Isometry3d& T_O_C, double focal_px,
                           int size) {
  Silhouette s{cv::Mat::zeros(size, size, CV_8UC1), cv::Mat::zeros(size, size, CV_64FC1)};
  const double c = 0.5 * (size - 1);
  const Eigen::Vector3d origin_O = T_O_C.translation();
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) {
      const Eigen::Vector3d ray_C((u - c) / focal_px, (v - c) / focal_px, 1.0);
      const double t = rays.first_hit(origin_O, T_O_C.linear() * ray_C);
      if (t <= 0) continue;
      s.mask.at<uint8_t>(v, u) = 255;
      s.depth.at<double>(v, u) = t;
    }
  }
  return s;
}

// Points spaced evenly along the external contours of a silhouette, with the contour's outward normal. A contour
// pixel's own ray can hit a face seen at a grazing angle well inside the true outline, so each point is the last hit
// of rays stepped outwards from the pixel's centre along the normal, in tenths of a pixel.
std::vector<ContourPoint> sample_contour(const Silhouette& s, const object_model::MeshRayCaster& rays,
                                         const Eigen::Isometry3d& T_O_C, double focal_px, int count) {
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat mask = s.mask.clone();
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  constexpr int kTangentReach = 3;  // contour pixels either side that give a point's tangent
  std::vector<std::pair<int, int>> usable;  // (contour, index)
  for (int c = 0; c < static_cast<int>(contours.size()); ++c) {
    if (contours[c].size() < 2 * kTangentReach + 1) continue;  // too small to have a direction
    for (int i = 0; i < static_cast<int>(contours[c].size()); ++i) usable.emplace_back(c, i);
  }
  std::vector<ContourPoint> points;
  if (usable.empty()) return points;
  const double centre = 0.5 * (s.mask.cols - 1);
  const int n = std::min<int>(count, static_cast<int>(usable.size()));
  points.reserve(n);
  for (int k = 0; k < n; ++k) {
    const auto [c, i] = usable[static_cast<size_t>(k) * usable.size() / n];
    const std::vector<cv::Point>& contour = contours[c];
    const int len = static_cast<int>(contour.size());
    const cv::Point& p = contour[i];
    const cv::Point tangent = contour[(i + kTangentReach) % len] - contour[(i - kTangentReach + len) % len];
    Eigen::Vector2d normal(tangent.y, -tangent.x);
    if (normal.norm() == 0) continue;
    normal.normalize();
    // Outward: the pixel a little along the normal is off the silhouette.
    const int u = static_cast<int>(std::lround(p.x + 2.5 * normal.x()));
    const int v = static_cast<int>(std::lround(p.y + 2.5 * normal.y()));
    if (u >= 0 && v >= 0 && u < s.mask.cols && v < s.mask.rows && s.mask.at<uint8_t>(v, u)) normal = -normal;
    Eigen::Vector3d p_C = Eigen::Vector3d::Zero();
    for (double step = 0; step <= 1.5; step += 0.1) {
      const Eigen::Vector3d ray_C((p.x + step * normal.x() - centre) / focal_px,
                                  (p.y + step * normal.y() - centre) / focal_px, 1.0);
      const double z = step == 0 ? s.depth.at<double>(p.y, p.x) : rays.first_hit(T_O_C.translation(),
                                                                                   T_O_C.linear() * ray_C);
      if (z <= 0) break;
      p_C = z * ray_C;
    }
    const Eigen::Vector3d n_C(normal.x(), normal.y(), 0.0);
    points.push_back({(T_O_C * p_C).cast<float>(), (T_O_C.linear() * n_C).normalized().cast<float>()});
  }
  return points;
}

template <typename T>
void put(std::ofstream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
bool get(std::ifstream& in, T* value) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(value), sizeof(T)));
}

}  // namespace

Status ContourModelOptions::validate() const {
  if (sphere_subdivisions < 0 || sphere_subdivisions > 5) {
    return Status::Error("sphere_subdivisions is " + std::to_string(sphere_subdivisions) +
                                   ": 0 to 5 (12 to 10242 viewpoints)");
  }
  if (points_per_view < 8 || points_per_view > 10000) {
    return Status::Error("points_per_view is " + std::to_string(points_per_view) + ": 8 to 10000");
  }
  if (!(sphere_radius_m > 0) || !std::isfinite(sphere_radius_m)) {
    return Status::Error("sphere_radius_m must be finite and positive");
  }
  if (image_size_px < 32 || image_size_px > 4096) {
    return Status::Error("image_size_px is " + std::to_string(image_size_px) + ": 32 to 4096");
  }
  return Status::Ok();
}

std::vector<Eigen::Vector3d> geodesic_directions(int subdivisions) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, g, 0}, {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},  {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},  {9, 8, 1}};
  for (Eigen::Vector3d& d : v) d.normalize();
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto middle = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> finer;
    finer.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int ab = middle(f[0], f[1]), bc = middle(f[1], f[2]), ca = middle(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  return v;
}

Eigen::Isometry3d viewpoint_pose(const Eigen::Vector3d& direction_O, const Eigen::Vector3d& centre_O, double radius_m) {
  const Eigen::Vector3d z = -direction_O.normalized();
  // Any x perpendicular to z: the world axis least aligned with it, made orthogonal.
  Eigen::Vector3d helper = Eigen::Vector3d::UnitX();
  if (std::abs(z.x()) > 0.9) helper = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  Eigen::Isometry3d T_O_C = Eigen::Isometry3d::Identity();
  T_O_C.linear() << x, z.cross(x), z;
  T_O_C.translation() = centre_O - radius_m * z;
  return T_O_C;
}

Status ContourModel::build(const object_model::TriangleMesh& mesh, const ContourModelOptions& options,
                           const std::string& mesh_sha256, ContourModel* model) {
  PF_RETURN_IF_ERROR(options.validate());
  if (mesh.vertices_m.empty() || mesh.triangles.empty()) return Status::Error("the mesh has no triangles");
  ContourModel built;
  built.options_ = options;
  built.mesh_sha256_ = mesh_sha256;
  built.centre_O_ = 0.5 * (mesh.min_corner_m() + mesh.max_corner_m());
  double radius = 0;
  for (const Eigen::Vector3d& v : mesh.vertices_m) radius = std::max(radius, (v - built.centre_O_).norm());
  if (radius >= options.sphere_radius_m) {
    return Status::Error("sphere_radius_m " + std::to_string(options.sphere_radius_m) +
                                   " m puts the viewpoints inside the mesh's bounding sphere (radius " +
                                   std::to_string(radius) + " m)");
  }
  // The focal length that fits the bounding sphere into the image, with a margin for the contour's tangents.
  const double half_angle = std::asin(radius / options.sphere_radius_m);
  const double focal_px = 0.45 * options.image_size_px / std::tan(half_angle);
  const object_model::MeshRayCaster rays(mesh);
  for (const Eigen::Vector3d& direction : geodesic_directions(options.sphere_subdivisions)) {
    const Eigen::Isometry3d T_O_C = viewpoint_pose(direction, built.centre_O_, options.sphere_radius_m);
    const Silhouette silhouette = cast_silhouette(rays, T_O_C, focal_px, options.image_size_px);
    ContourView view;
    view.direction_O = direction.cast<float>();
    view.points = sample_contour(silhouette, rays, T_O_C, focal_px, options.points_per_view);
    if (view.points.empty()) {
      return Status::Error("the mesh shows no contour from direction (" + std::to_string(direction.x()) +
                                     ", " + std::to_string(direction.y()) + ", " + std::to_string(direction.z()) +
                                     ")");
    }
    built.views_.push_back(std::move(view));
  }
  *model = std::move(built);
  return Status::Ok();
}

const ContourView& ContourModel::nearest_view(const Eigen::Vector3d& camera_position_O) const {
  const Eigen::Vector3f direction = (camera_position_O - centre_O_).normalized().cast<float>();
  size_t best = 0;
  float best_dot = -2;
  for (size_t i = 0; i < views_.size(); ++i) {
    const float d = views_[i].direction_O.dot(direction);
    if (d > best_dot) best_dot = d, best = i;
  }
  return views_[best];
}

Status ContourModel::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error(path + ": cannot be written");
  out.write(kMagic, sizeof(kMagic));
  put(out, static_cast<int32_t>(options_.sphere_subdivisions));
  put(out, static_cast<int32_t>(options_.points_per_view));
  put(out, options_.sphere_radius_m);
  put(out, static_cast<int32_t>(options_.image_size_px));
  for (int a = 0; a < 3; ++a) put(out, centre_O_[a]);
  std::array<char, 64> sha{};
  std::memcpy(sha.data(), mesh_sha256_.data(), std::min(sha.size(), mesh_sha256_.size()));
  out.write(sha.data(), sha.size());
  put(out, static_cast<uint32_t>(views_.size()));
  for (const ContourView& view : views_) {
    for (int a = 0; a < 3; ++a) put(out, view.direction_O[a]);
    put(out, static_cast<uint32_t>(view.points.size()));
    for (const ContourPoint& p : view.points) {
      for (int a = 0; a < 3; ++a) put(out, p.p_O[a]);
      for (int a = 0; a < 3; ++a) put(out, p.n_O[a]);
    }
  }
  out.flush();
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Status ContourModel::load(const std::string& path, ContourModel* model) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot be opened");
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    return Status::Error(path + ": not a contour model (pushflow-contour-model writes them)");
  }
  ContourModel loaded;
  int32_t subdivisions = 0, points = 0, size = 0;
  std::array<char, 64> sha{};
  uint32_t views = 0;
  bool ok = get(in, &subdivisions) && get(in, &points) && get(in, &loaded.options_.sphere_radius_m) && get(in, &size);
  for (int a = 0; a < 3 && ok; ++a) ok = get(in, &loaded.centre_O_[a]);
  ok = ok && in.read(sha.data(), sha.size()) && get(in, &views);
  if (!ok) return Status::Error(path + ": truncated header");
  loaded.options_.sphere_subdivisions = subdivisions;
  loaded.options_.points_per_view = points;
  loaded.options_.image_size_px = size;
  if (Status valid = loaded.options_.validate(); !valid.ok()) return valid.prepend(path + ": ");
  loaded.mesh_sha256_.assign(sha.data(), strnlen(sha.data(), sha.size()));
  const size_t expected = geodesic_directions(subdivisions).size();
  if (views != expected) {
    return Status::Error(path + ": " + std::to_string(views) + " views, but " +
                                   std::to_string(subdivisions) + " subdivisions make " + std::to_string(expected));
  }
  loaded.views_.resize(views);
  for (uint32_t v = 0; v < views; ++v) {
    ContourView& view = loaded.views_[v];
    uint32_t n = 0;
    ok = true;
    for (int a = 0; a < 3 && ok; ++a) ok = get(in, &view.direction_O[a]);
    ok = ok && get(in, &n);
    if (!ok || n == 0 || n > static_cast<uint32_t>(points)) {
      return Status::Error(path + ": view " + std::to_string(v) + (ok ? " has " + std::to_string(n) +
                                     " points, 1 to " + std::to_string(points) + " expected" : ": truncated"));
    }
    view.points.resize(n);
    for (ContourPoint& p : view.points) {
      for (int a = 0; a < 3 && ok; ++a) ok = get(in, &p.p_O[a]);
      for (int a = 0; a < 3 && ok; ++a) ok = get(in, &p.n_O[a]);
    }
    if (!ok) return Status::Error(path + ": view " + std::to_string(v) + ": truncated");
    for (const ContourPoint& p : view.points) {
      if (!p.p_O.allFinite() || !p.n_O.allFinite()) {
        return Status::Error(path + ": view " + std::to_string(v) + ": a point or normal is not finite");
      }
    }
    if (!view.direction_O.allFinite() || std::abs(view.direction_O.norm() - 1.0f) > 1e-3f) {
      return Status::Error(path + ": view " + std::to_string(v) + ": its direction is not a unit vector");
    }
  }
  char extra;
  if (in.read(&extra, 1)) return Status::Error(path + ": bytes after the last view");
  *model = std::move(loaded);
  return Status::Ok();
}

}  // namespace pushflow::region_tracking
