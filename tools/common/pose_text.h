#pragma once
// The text form of a rigid transform on the tools' command lines (--T-R-C, --T-M-O): "x,y,z,qw,qx,qy,qz", a
// translation in metres and a unit quaternion, the order rosbag_source's T_R_C parameter takes.

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace pushflow::tool_cli {

// False, with `error` saying why ("needs seven numbers ...", "has a quaternion of norm 2 ..."), for anything but seven
// finite numbers whose last four are a unit quaternion (to 1e-3).
inline bool parse_pose_text(const std::string& text, Eigen::Isometry3d* T, std::string* error) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x)) {
      *error = "needs seven numbers x,y,z,qw,qx,qy,qz, got '" + text + "'";
      return false;
    }
    v.push_back(x);
  }
  if (v.size() != 7) {
    *error = "needs seven numbers x,y,z,qw,qx,qy,qz, got " + std::to_string(v.size()) + " in '" + text + "'";
    return false;
  }
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    *error = "has a quaternion of norm " + std::to_string(q.norm()) + ", not a rotation (norm 1): '" + text + "'";
    return false;
  }
  *T = Eigen::Isometry3d::Identity();
  T->linear() = q.normalized().toRotationMatrix();
  T->translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}

// The seven numbers of T, the quaternion with qw >= 0.
inline std::vector<double> pose_values(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = T.translation();
  return {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
}

}  // namespace pushflow::tool_cli
