#include <sim/world_config.h>

#include "mjcf_builder.h"

#include <pushflow/assets.h>

#include <cmath>

namespace pushflow::sim {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace

Status PushWorldConfig::validate() const {
  PF_CHECK(positive(physics_hz) && physics_hz >= 100 && physics_hz <= 10000)
      << "physics_hz must be in [100, 10000], got " << physics_hz;
  const RobotConfig& r = robot;
  PF_CHECK(positive(r.length_m) && positive(r.width_m)) << "robot length_m and width_m must be positive";
  PF_CHECK(r.length_m > 0.2 && r.width_m > 0.3) << "robot footprint too small for its wheels (length > 0.2 m, width > 0.3 m)";
  PF_CHECK(positive(r.mass_kg)) << "robot mass_kg must be positive, got " << r.mass_kg;
  PF_CHECK(positive(r.v_max_mps) && positive(r.w_max_radps)) << "robot velocity limits must be positive";
  PF_CHECK(positive(r.a_max_mps2) && positive(r.alpha_max_radps2))
      << "robot acceleration limits must be positive";
  PF_CHECK(r.velocity_time_constant_s >= 5.0 / physics_hz && r.velocity_time_constant_s <= 1.0)
      << "robot velocity_time_constant_s must be in [5 physics steps, 1 s] for a stable servo, got "
      << r.velocity_time_constant_s;
  PF_CHECK(non_negative(r.bumper_friction)) << "robot bumper_friction must be >= 0";
  PF_CHECK(positive(r.cmd_timeout_s)) << "robot cmd_timeout_s must be positive";
  PF_CHECK(box.size_m.allFinite() && (box.size_m.array() > 0.01).all()) << "box size_m must be > 1 cm on every axis";
  PF_CHECK(positive(box.nominal_mass_kg)) << "box nominal_mass_kg must be positive";
  const RandomizationConfig& z = randomization;
  PF_CHECK(non_negative(z.ground_friction_min) && z.ground_friction_max >= z.ground_friction_min)
      << "ground friction range must satisfy 0 <= min <= max, got [" << z.ground_friction_min << ", "
      << z.ground_friction_max << "]";
  PF_CHECK(std::isfinite(z.ground_friction_max)) << "ground_friction_max must be finite";
  PF_CHECK(positive(z.box_mass_min_kg) && z.box_mass_max_kg >= z.box_mass_min_kg && std::isfinite(z.box_mass_max_kg))
      << "box mass range must satisfy 0 < min <= max, got [" << z.box_mass_min_kg << ", " << z.box_mass_max_kg << "]";
  PF_CHECK(z.box_com_offset_max_m.allFinite() && (z.box_com_offset_max_m.array() >= 0).all() &&
           (z.box_com_offset_max_m.array() < box.size_m.head<2>().array() / 2).all())
      << "box_com_offset_max_m must be >= 0 and inside the box";
  PF_CHECK(non_negative(z.robot_yaw_max_rad) && z.robot_yaw_max_rad <= M_PI / 4)
      << "robot_yaw_max_rad must be in [0, pi/4]";
  PF_CHECK(non_negative(z.box_yaw_max_rad) && z.box_yaw_max_rad <= M_PI / 3) << "box_yaw_max_rad must be in [0, pi/3]";
  PF_CHECK(non_negative(z.lateral_offset_max_ratio) && z.lateral_offset_max_ratio <= 1.0)
      << "lateral_offset_max_ratio must be in [0, 1]";
  PF_CHECK(non_negative(z.start_gap_max_m) && z.start_gap_max_m <= 5.0) << "start_gap_max_m must be in [0, 5]";
  const CameraConfig& c = camera;
  PF_CHECK(c.width_px >= 16 && c.width_px <= 4096 && c.height_px >= 16 && c.height_px <= 4096)
      << "camera size must be in [16, 4096] px, got " << c.width_px << "x" << c.height_px;
  PF_CHECK(std::isfinite(c.fovy_rad) && c.fovy_rad > 0.1 && c.fovy_rad < 3.0) << "camera fovy_rad must be in (0.1, 3)";
  for (const double f : {c.fx_px, c.fy_px})
    PF_CHECK(f == 0 || (std::isfinite(f) && f >= 1 && f <= 100000))
        << "camera fx_px and fy_px must be 0 (from fovy_rad) or in [1, 100000] px, got " << f;
  PF_CHECK(c.cx_px == 0 || (std::isfinite(c.cx_px) && c.cx_px > 0 && c.cx_px < c.width_px))
      << "camera cx_px must be 0 (the centre) or inside the image width (0, " << c.width_px << ") px, got " << c.cx_px;
  PF_CHECK(c.cy_px == 0 || (std::isfinite(c.cy_px) && c.cy_px > 0 && c.cy_px < c.height_px))
      << "camera cy_px must be 0 (the centre) or inside the image height (0, " << c.height_px << ") px, got "
      << c.cy_px;
  const double fx = c.intrinsics_px()[0], fy = c.intrinsics_px()[1];
  PF_CHECK(fx / fy >= 0.25 && fx / fy <= 4 && c.render_height_px() <= 4096 && c.render_height_px() >= 16)
      << "camera fx/fy = " << fx / fy << " is outside [0.25, 4] or draws the image outside 16..4096 rows";
  PF_CHECK(c.position_R_m.allFinite()) << "camera position_R_m must be finite";
  PF_CHECK(c.mount_error.matrix().allFinite() &&
           (c.mount_error.linear() * c.mount_error.linear().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6)
      << "camera mount_error must be a rigid transform";
  PF_CHECK(std::isfinite(c.pitch_down_rad) && std::abs(c.pitch_down_rad) < M_PI / 2)
      << "camera pitch_down_rad must be in (-pi/2, pi/2)";
  const EpisodeConfig& e = episode;
  PF_CHECK(e.goal_xy_m.allFinite()) << "episode goal must be finite";
  PF_CHECK(non_negative(e.success_radius_m)) << "episode success_radius_m must be >= 0";
  PF_CHECK(non_negative(e.arrival_radius_m)) << "episode arrival_radius_m must be >= 0";
  PF_CHECK(non_negative(e.settle_s)) << "episode settle_s must be >= 0";
  PF_CHECK(positive(e.contact_lost_s)) << "episode contact_lost_s must be positive";
  PF_CHECK(positive(e.contact_distance_m) && e.contact_distance_m <= 0.1)
      << "episode contact_distance_m must be in (0, 0.1]";
  PF_CHECK(positive(e.timeout_s)) << "episode timeout_s must be positive";
  PF_CHECK(e.box_start_xy_m.allFinite()) << "episode box_start_xy_m must be finite";
  const ClutterConfig& k = clutter;
  for (const int n : {k.boxes, k.lookalikes, k.cylinders, k.occluders})
    PF_CHECK(n >= 0 && n <= 50) << "clutter object counts must be in [0, 50], got " << n;
  PF_CHECK(k.walls >= 0 && k.walls <= 4) << "clutter walls must be in [0, 4], got " << k.walls;
  PF_CHECK(k.textures == "train" || k.textures == "unseen")
      << "clutter textures must be \"train\" or \"unseen\", got \"" << k.textures << "\"";
  PF_CHECK(std::isfinite(k.corridor_m) && k.corridor_m >= 0.5 && k.corridor_m <= 10)
      << "clutter corridor_m must be in [0.5, 10] (the robot's half width and more), got " << k.corridor_m;
  PF_CHECK(std::isfinite(k.region_m) && k.region_m > k.corridor_m + 0.5 && k.region_m <= 30)
      << "clutter region_m must be in (corridor_m + 0.5, 30], got " << k.region_m;
  return Status::Ok();
}

void CameraConfig::set_mount(const Eigen::Isometry3d& T_R_C) {
  mount_error = Eigen::Isometry3d::Identity();
  mount_error = camera_mount_R_C(*this).inverse() * T_R_C;
}

Eigen::Vector4d CameraConfig::intrinsics_px() const {
  const double fy = fy_px > 0 ? fy_px : 0.5 * height_px / std::tan(fovy_rad / 2);
  // Pixel centres count from 0, so the image's centre lies at ((width - 1) / 2, (height - 1) / 2).
  return {fx_px > 0 ? fx_px : fy, fy, cx_px > 0 ? cx_px : 0.5 * (width_px - 1), cy_px > 0 ? cy_px : 0.5 * (height_px - 1)};
}

int CameraConfig::render_height_px() const {
  const Eigen::Vector4d k = intrinsics_px();
  return k[0] == k[1] ? height_px : static_cast<int>(std::lround(height_px * k[0] / k[1]));
}

Status PushWorldConfig::find_asset(const std::string& name, std::string* path) const {
  if (assets_dir.empty()) return pushflow::find_asset(name, path);
  *path = assets_dir + "/" + name;
  return Status::Ok();
}

bool clutter_preset(const std::string& name, ClutterConfig* clutter) {
  // boxes, look-alikes, cylinders, walls, occluders, shadows, textures
  if (name == "none") *clutter = ClutterConfig();
  else if (name == "train") *clutter = ClutterConfig{4, 1, 3, 2, 1, true, "train"};
  else if (name == "unseen") *clutter = ClutterConfig{5, 2, 4, 3, 2, true, "unseen"};
  else return false;
  return true;
}

}  // namespace pushflow::sim
