#pragma once
// Writes the MJCF (MuJoCo XML) of the pushing world from a config. Internal to the sim library.

#include <sim/box_model.h>
#include <sim/world_config.h>

#include <string>

namespace pushflow::sim {

// The kinds of clutter object, in the order the model holds them.
enum class ClutterKind { kBox, kLookalike, kCylinder, kWall, kOccluder };
inline constexpr int kClutterLooks = 6;  // textures per set

// Names of the model elements PushWorld looks up.
namespace mjcf_names {
inline constexpr const char* kFloor = "floor";
inline constexpr const char* kRobotBody = "robot";
inline constexpr const char* kRobotX = "robot_x";
inline constexpr const char* kRobotY = "robot_y";
inline constexpr const char* kRobotYaw = "robot_yaw";
inline constexpr const char* kRobotChassis = "robot_chassis";
inline constexpr const char* kRobotBumper = "robot_bumper";
inline constexpr const char* kDriveX = "drive_x";
inline constexpr const char* kDriveY = "drive_y";
inline constexpr const char* kDriveYaw = "drive_yaw";
inline constexpr const char* kCamera = "robot_camera";
inline constexpr const char* kBoxBody = "box";
inline constexpr const char* kBoxJoint = "box_free";
inline constexpr const char* kBoxCollision = "box_collision";
inline constexpr const char* kBoxVisual = "box_visual";
// Clutter (ClutterConfig): body "clutter_<kind>_<i>" (one geom each), materials "clutter_<k>" (k < kClutterLooks).
std::string clutter_body(ClutterKind kind, int i);
std::string clutter_material(int k);
}  // namespace mjcf_names

// `box_mesh` is drawn with `texture_path` (a PNG); the collision shape is a box of config.box.size_m.
std::string build_mjcf(const PushWorldConfig& config, const BoxMesh& box_mesh, const std::string& texture_path);

// The camera in the robot frame, T_R_C (OpenCV axes: x right, y down, z forward), its mount_error included.
Eigen::Isometry3d camera_mount_R_C(const CameraConfig& camera);

}  // namespace pushflow::sim
