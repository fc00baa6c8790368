#include "mjcf_builder.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace pushflow::sim {
namespace {

// Heights of the robot's parts above the floor. The robot never touches the floor (its joints are planar), so
// its geoms start above it; the bumper is as high as the chassis so that the camera sees its top edge.
constexpr double kChassisBottomM = 0.05;
constexpr double kChassisTopM = 0.30;
constexpr double kBumperDepthM = 0.05;
constexpr double kWheelRadiusM = 0.165;
constexpr double kWheelWidthM = 0.11;
constexpr double kBodyHeightM = 0.39;  // for the inertia of the base

// Collision bits: the floor touches the box, the robot touches only the box.
constexpr int kFloorBits = 1;
constexpr int kRobotBits = 2;
constexpr int kBoxBits = kFloorBits | kRobotBits;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// Husky-like body: chassis, bumper, wheels, top plate, camera mast and camera housing.
void write_robot(std::ostringstream& x, const PushWorldConfig& c) {
  const RobotConfig& r = c.robot;
  const double half_l = r.length_m / 2, half_w = r.width_m / 2;
  const double chassis_half_h = (kChassisTopM - kChassisBottomM) / 2, chassis_mid_z = (kChassisTopM + kChassisBottomM) / 2;
  const double chassis_front = half_l - kBumperDepthM;
  // Inertia of a uniform block of the footprint: stable servo gains follow from it.
  const double izz = r.mass_kg * (r.length_m * r.length_m + r.width_m * r.width_m) / 12.0;
  const Eigen::Isometry3d T_R_C = camera_mount_R_C(c.camera);
  const Eigen::Vector3d cam = T_R_C.translation();

  x << "  <body name=\"" << mjcf_names::kRobotBody << "\" pos=\"0 0 0\">\n"
    << "   <joint name=\"" << mjcf_names::kRobotX << "\" type=\"slide\" axis=\"1 0 0\"/>\n"
    << "   <joint name=\"" << mjcf_names::kRobotY << "\" type=\"slide\" axis=\"0 1 0\"/>\n"
    << "   <joint name=\"" << mjcf_names::kRobotYaw << "\" type=\"hinge\" axis=\"0 0 1\"/>\n"
    << "   <inertial pos=\"0 0 0.2\" mass=\"" << num(r.mass_kg) << "\" diaginertia=\""
    << num(r.mass_kg * (r.width_m * r.width_m + kBodyHeightM * kBodyHeightM) / 12) << " "
    << num(r.mass_kg * (r.length_m * r.length_m + kBodyHeightM * kBodyHeightM) / 12) << " " << num(izz) << "\"/>\n";
  // Collision geoms first and contiguous: chassis (wheels included, so the footprint is one rectangle), then bumper.
  // No contact margin: MuJoCo 2.2's box-box test reports false penetrations with one.
  x << "   <geom name=\"" << mjcf_names::kRobotChassis << "\" type=\"box\" material=\"chassis\" contype=\"" << kRobotBits
    << "\" conaffinity=\"" << kRobotBits << "\" friction=\"" << num(r.bumper_friction) << " 0 0\" pos=\""
    << num((chassis_front - half_l) / 2) << " 0 " << num(chassis_mid_z) << "\" size=\""
    << num((chassis_front + half_l) / 2) << " " << num(half_w) << " " << num(chassis_half_h) << "\"/>\n";
  x << "   <geom name=\"" << mjcf_names::kRobotBumper << "\" type=\"box\" material=\"bumper\" contype=\"" << kRobotBits
    << "\" conaffinity=\"" << kRobotBits << "\" friction=\"" << num(r.bumper_friction) << " 0 0\" pos=\""
    << num(half_l - kBumperDepthM / 2) << " 0 " << num(chassis_mid_z) << "\" size=\"" << num(kBumperDepthM / 2)
    << " " << num(half_w) << " " << num(chassis_half_h) << "\"/>\n";
  // Visual-only parts.
  const char* visual = " contype=\"0\" conaffinity=\"0\" mass=\"0\"";
  for (int side = -1; side <= 1; side += 2) {
    for (double wheel_x : {0.256, -0.256}) {
      x << "   <geom type=\"cylinder\" material=\"tyre\"" << visual << " pos=\"" << num(wheel_x) << " "
        << num(side * (half_w - kWheelWidthM / 2)) << " " << num(kWheelRadiusM) << "\" euler=\"1.5708 0 0\" size=\""
        << num(kWheelRadiusM) << " " << num(kWheelWidthM / 2) << "\"/>\n";
    }
  }
  x << "   <geom type=\"box\" material=\"top_plate\"" << visual << " pos=\"" << num((chassis_front - half_l) / 2 - 0.02)
    << " 0 " << num(kChassisTopM + 0.005) << "\" size=\"" << num((chassis_front + half_l) / 2 - 0.06) << " "
    << num(half_w - kWheelWidthM - 0.02) << " 0.005\"/>\n";
  x << "   <geom type=\"cylinder\" material=\"mast\"" << visual << " fromto=\"" << num(cam.x() - 0.06) << " "
    << num(cam.y()) << " " << num(kChassisTopM) << " " << num(cam.x() - 0.06) << " " << num(cam.y()) << " "
    << num(cam.z()) << "\" size=\"0.015\"/>\n";
  x << "   <geom type=\"box\" material=\"camera_housing\"" << visual << " pos=\"" << num(cam.x() - 0.03) << " "
    << num(cam.y()) << " " << num(cam.z()) << "\" size=\"0.015 0.0875 0.015\"/>\n";

  // MuJoCo cameras look along -z with y up; xyaxes lists the camera's x and y axes in the body frame.
  const Eigen::Matrix3d R_R_C = T_R_C.linear();
  const Eigen::Vector3d mj_x = R_R_C.col(0), mj_y = -R_R_C.col(1);
  x << "   <camera name=\"" << mjcf_names::kCamera << "\" pos=\"" << vec(cam) << "\" xyaxes=\"" << vec(mj_x) << " "
    << vec(mj_y) << "\" fovy=\"" << num(c.camera.fovy_rad * 180.0 / M_PI) << "\"/>\n"
    << "  </body>\n";
}

void write_box(std::ostringstream& x, const PushWorldConfig& c) {
  const Eigen::Vector3d half = c.box.size_m / 2;
  const double m = c.box.nominal_mass_kg;
  const Eigen::Vector3d s = c.box.size_m;
  x << "  <body name=\"" << mjcf_names::kBoxBody << "\" pos=\"0 0 " << num(half.z()) << "\">\n"
    << "   <freejoint name=\"" << mjcf_names::kBoxJoint << "\"/>\n"
    << "   <inertial pos=\"0 0 0\" mass=\"" << num(m) << "\" diaginertia=\""
    << num(m * (s.y() * s.y() + s.z() * s.z()) / 12) << " " << num(m * (s.x() * s.x() + s.z() * s.z()) / 12) << " "
    << num(m * (s.x() * s.x() + s.y() * s.y()) / 12) << "\"/>\n"
    // Zero friction here so that MuJoCo's max-rule picks the floor's or the bumper's coefficient for each contact.
    << "   <geom name=\"" << mjcf_names::kBoxCollision << "\" type=\"box\" group=\"3\" contype=\"" << kBoxBits
    << "\" conaffinity=\"" << kBoxBits << "\" friction=\"0 0 0\" size=\"" << vec(half) << "\" rgba=\"1 0 0 0.3\"/>\n"
    << "   <geom name=\"" << mjcf_names::kBoxVisual << "\" type=\"mesh\" mesh=\"box_mesh\" material=\"cardboard\""
    << " contype=\"0\" conaffinity=\"0\" mass=\"0\"/>\n"
    << "  </body>\n";
}

void write_box_mesh_asset(std::ostringstream& x, const BoxMesh& mesh) {
  x << "  <mesh name=\"box_mesh\" vertex=\"";
  for (const auto& p : mesh.positions_m) x << vec(p) << " ";
  x << "\"\n        normal=\"";
  for (const auto& n : mesh.normals) x << vec(n) << " ";
  // MuJoCo's texture rows start at the image top, the PLY's v at the image bottom.
  x << "\"\n        texcoord=\"";
  for (const auto& t : mesh.uv) x << num(t.x()) << " " << num(1.0 - t.y()) << " ";
  x << "\"\n        face=\"";
  for (const auto& f : mesh.triangles) x << f[0] << " " << f[1] << " " << f[2] << " ";
  x << "\"/>\n";
}

// The clutter's looks: six cube-mapped textures per set. "unseen" shares no colour or pattern with "train".
struct ClutterLook {
  const char* builtin;
  const char* rgb1;
  const char* rgb2;
  const char* mark;  // "none" or "random"
  const char* random;
};
constexpr ClutterLook kTrainLooks[] = {
    {"checker", "0.70 0.20 0.20", "0.90 0.90 0.90", "none", "0"},
    {"gradient", "0.20 0.40 0.80", "0.10 0.10 0.30", "none", "0"},
    {"flat", "0.30 0.60 0.30", "0.10 0.20 0.10", "random", "0.3"},
    {"checker", "0.10 0.10 0.10", "0.80 0.70 0.20", "none", "0"},
    {"flat", "0.85 0.85 0.80", "0.40 0.40 0.40", "random", "0.05"},
    {"gradient", "0.60 0.40 0.20", "0.30 0.20 0.10", "none", "0"},  // cardboard-brown
};
constexpr ClutterLook kUnseenLooks[] = {
    {"checker", "0.45 0.10 0.55", "0.10 0.55 0.50", "none", "0"},
    {"gradient", "0.95 0.55 0.10", "0.95 0.95 0.95", "none", "0"},
    {"flat", "0.50 0.05 0.05", "0.95 0.80 0.80", "random", "0.2"},
    {"checker", "0.05 0.35 0.05", "0.02 0.02 0.02", "none", "0"},
    {"flat", "0.20 0.75 0.85", "0.05 0.15 0.20", "random", "0.1"},
    {"gradient", "0.80 0.75 0.30", "0.45 0.45 0.50", "none", "0"},
};

void write_clutter_assets(std::ostringstream& x, const ClutterConfig& k) {
  const auto& looks = k.textures == "unseen" ? kUnseenLooks : kTrainLooks;
  for (int i = 0; i < kClutterLooks; ++i) {
    const ClutterLook& l = looks[i];
    x << "  <texture name=\"" << mjcf_names::clutter_material(i) << "\" type=\"cube\" builtin=\"" << l.builtin
      << "\" rgb1=\"" << l.rgb1 << "\" rgb2=\"" << l.rgb2 << "\" mark=\"" << l.mark << "\" random=\"" << l.random
      << "\" markrgb=\"" << l.rgb2 << "\" width=\"128\" height=\"128\"/>\n"
      << "  <material name=\"" << mjcf_names::clutter_material(i) << "\" texture=\"" << mjcf_names::clutter_material(i)
      << "\" specular=\"0.1\" reflectance=\"0\"/>\n";
  }
}

// Mocap bodies (placed by PushWorld at each trial, occluders at each step), visual only: no contact, no mass.
void write_clutter_bodies(std::ostringstream& x, const ClutterConfig& k) {
  const auto body = [&x](ClutterKind kind, int i, const std::string& geom) {
    x << "  <body name=\"" << mjcf_names::clutter_body(kind, i) << "\" mocap=\"true\" pos=\"0 0 0.5\">\n"
      << "   <geom " << geom << " contype=\"0\" conaffinity=\"0\" mass=\"0\"/>\n  </body>\n";
  };
  for (int i = 0; i < k.boxes; ++i)
    body(ClutterKind::kBox, i, "type=\"box\" size=\"0.2 0.2 0.2\" material=\"clutter_0\"");
  for (int i = 0; i < k.lookalikes; ++i)
    body(ClutterKind::kLookalike, i, "type=\"mesh\" mesh=\"box_mesh\" material=\"cardboard\"");
  for (int i = 0; i < k.cylinders; ++i)
    body(ClutterKind::kCylinder, i, "type=\"cylinder\" size=\"0.15 0.3\" material=\"clutter_0\"");
  for (int i = 0; i < k.walls; ++i)
    body(ClutterKind::kWall, i, "type=\"box\" size=\"0.05 4 1.25\" material=\"clutter_0\"");
  for (int i = 0; i < k.occluders; ++i)
    body(ClutterKind::kOccluder, i, "type=\"box\" size=\"0.03 0.02 0.3\" material=\"clutter_0\"");
}

}  // namespace

namespace mjcf_names {
std::string clutter_body(ClutterKind kind, int i) {
  static const char* const kinds[] = {"box", "lookalike", "cylinder", "wall", "occluder"};
  return std::string("clutter_") + kinds[static_cast<int>(kind)] + "_" + std::to_string(i);
}
std::string clutter_material(int k) { return "clutter_" + std::to_string(k); }
}  // namespace mjcf_names

Eigen::Isometry3d camera_mount_R_C(const CameraConfig& camera) {
  const double s = std::sin(camera.pitch_down_rad), c = std::cos(camera.pitch_down_rad);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // image right = robot's right
  R.col(2) = Eigen::Vector3d(c, 0, -s);  // optical axis: forward, pitched down
  R.col(1) = R.col(2).cross(R.col(0));   // image down
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = camera.position_R_m;
  return T * camera.mount_error;
}

std::string build_mjcf(const PushWorldConfig& c, const BoxMesh& box_mesh, const std::string& texture_path) {
  std::ostringstream x;
  x << "<mujoco model=\"pushflow_push_world\">\n"
    << " <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << " <option timestep=\"" << num(1.0 / c.physics_hz) << "\" integrator=\"Euler\" cone=\"elliptic\"/>\n"
    // The depth planes (znear, zfar) are multiples of the extent. mj_setConst (each trial's physics) recomputes
    // it from the bodies, so the renderer reads the planes at each render.
    << " <statistic extent=\"1\" center=\"0 0 0.3\"/>\n"
    << " <visual>\n"
    << "  <global offwidth=\"" << c.camera.width_px << "\" offheight=\"" << c.camera.render_height_px() << "\"/>\n"
    // Speed: no shadow map, no multisampling, no reflections (materials have reflectance 0).
    << "  <quality shadowsize=\"" << (c.clutter.shadows ? 2048 : 0) << "\" offsamples=\"0\"/>\n"
    << "  <map znear=\"0.05\" zfar=\"50\"/>\n"
    << "  <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.35 0.35 0.35\" specular=\"0 0 0\"/>\n"
    << " </visual>\n"
    << " <asset>\n"
    << "  <texture name=\"cardboard\" type=\"2d\" file=\"" << texture_path << "\"/>\n"
    << "  <material name=\"cardboard\" texture=\"cardboard\" specular=\"0.05\" shininess=\"0.1\" reflectance=\"0\"/>\n"
    << "  <texture name=\"floor\" type=\"2d\" builtin=\"checker\" rgb1=\"0.42 0.42 0.43\" rgb2=\"0.50 0.50 0.50\""
    << " mark=\"random\" random=\"0.02\" markrgb=\"0.25 0.25 0.25\" width=\"512\" height=\"512\"/>\n"
    << "  <material name=\"floor\" texture=\"floor\" texrepeat=\"1 1\" texuniform=\"true\" specular=\"0.1\""
    << " reflectance=\"0\"/>\n"
    << "  <material name=\"chassis\" rgba=\"0.15 0.15 0.15 1\" specular=\"0.2\"/>\n"
    << "  <material name=\"bumper\" rgba=\"0.08 0.08 0.08 1\" specular=\"0.3\"/>\n"
    << "  <material name=\"top_plate\" rgba=\"0.95 0.75 0.05 1\" specular=\"0.2\"/>\n"
    << "  <material name=\"tyre\" rgba=\"0.05 0.05 0.05 1\"/>\n"
    << "  <material name=\"mast\" rgba=\"0.6 0.6 0.62 1\"/>\n"
    << "  <material name=\"camera_housing\" rgba=\"0.2 0.2 0.22 1\"/>\n";
  write_box_mesh_asset(x, box_mesh);
  if (c.clutter.enabled()) write_clutter_assets(x, c.clutter);
  x << " </asset>\n"
    << " <worldbody>\n"
    << "  <light name=\"sun\" directional=\"true\" castshadow=\"" << (c.clutter.shadows ? "true" : "false")
    // With shadows the sun stands lower and ahead, so that shadows fall towards the camera, where it sees them.
    << "\" pos=\"0 0 6\" dir=\"" << (c.clutter.shadows ? "-0.6 0.5 -1" : "0.3 0.2 -1") << "\""
    << " diffuse=\"0.45 0.45 0.45\" specular=\"0.1 0.1 0.1\"/>\n"
    << "  <geom name=\"" << mjcf_names::kFloor << "\" type=\"plane\" size=\"40 40 2\" material=\"floor\" contype=\""
    << kFloorBits << "\" conaffinity=\"" << kFloorBits << "\" friction=\"0.4 0 0\"/>\n";
  write_robot(x, c);
  write_box(x, c);
  write_clutter_bodies(x, c.clutter);
  const RobotConfig& r = c.robot;
  const double izz = r.mass_kg * (r.length_m * r.length_m + r.width_m * r.width_m) / 12.0;
  const double kv_linear = r.mass_kg / r.velocity_time_constant_s, kv_yaw = izz / r.velocity_time_constant_s;
  // Force limits: enough to accelerate the base at several times its ramp while pushing the box.
  const double force_limit = 4 * r.mass_kg * r.a_max_mps2 + 200.0;
  const double torque_limit = 4 * izz * r.alpha_max_radps2 + 100.0;
  x << " </worldbody>\n"
    << " <actuator>\n"
    << "  <velocity name=\"" << mjcf_names::kDriveX << "\" joint=\"" << mjcf_names::kRobotX << "\" kv=\""
    << num(kv_linear) << "\" forcelimited=\"true\" forcerange=\"" << num(-force_limit) << " " << num(force_limit)
    << "\"/>\n"
    << "  <velocity name=\"" << mjcf_names::kDriveY << "\" joint=\"" << mjcf_names::kRobotY << "\" kv=\""
    << num(kv_linear) << "\" forcelimited=\"true\" forcerange=\"" << num(-force_limit) << " " << num(force_limit)
    << "\"/>\n"
    << "  <velocity name=\"" << mjcf_names::kDriveYaw << "\" joint=\"" << mjcf_names::kRobotYaw << "\" kv=\""
    << num(kv_yaw) << "\" forcelimited=\"true\" forcerange=\"" << num(-torque_limit) << " " << num(torque_limit)
    << "\"/>\n"
    << " </actuator>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace pushflow::sim
