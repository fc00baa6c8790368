#pragma once
// Configuration of the simulated pushing world: robot, box, randomization ranges, camera, episode rules.
// Every field has a default that reproduces the reference set-up (Husky A200-class robot, 0.49 x 0.33 x 0.365 m
// 4 kg moving box, ZED-like camera at 640x360). Check a filled-in config with validate() before building a world.

#include <pushflow/status.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace pushflow::sim {

// Differential-drive base, modelled as a planar body (x, y, yaw) whose velocities are servoed to the command.
struct RobotConfig {
  double length_m = 0.99;  // footprint along x_R, bumper included
  double width_m = 0.67;   // footprint along y_R; also the width of the flat front bumper
  double mass_kg = 50.0;
  double v_max_mps = 1.0;              // |v| limit; commands beyond it are clamped
  double w_max_radps = 2.0;            // |w| limit
  double a_max_mps2 = 3.0;         // ramp of the velocity set-point (Husky controller default)
  double alpha_max_radps2 = 6.0;   // ramp of the yaw-rate set-point
  double velocity_time_constant_s = 0.02;  // how fast the base tracks its set-point (servo gain = mass / tau)
  double bumper_friction = 0.4;        // Coulomb friction between bumper and box
  double cmd_timeout_s = 0.5;          // no command for this long -> the set-point goes to zero
};

// The pushed object: a uniform box sliding on the floor. Its model file (obj_000001.ply, found with the texture in
// assets_dir or the shared assets) says how large it is: PushWorld::create() sets size_m to the model's extent.
struct BoxConfig {
  Eigen::Vector3d size_m{0.49, 0.33, 0.365};  // along x_O, y_O, z_O; the shipped model's, replaced by the model's
  double nominal_mass_kg = 4.0;               // used when the mass range is empty (min == max == 0)
};

// Which face of the box the robot starts behind.
enum class PushedFace {
  kLongFace,   // the x_O-z_O face (normal -y_O; 0.49 x 0.365 m on the shipped box): pushed along +y_O
  kShortFace,  // the y_O-z_O face (normal -x_O; 0.33 x 0.365 m on the shipped box): pushed along +x_O
};

// Per-trial randomization. Each trial draws uniformly inside these ranges; min == max fixes a value.
struct RandomizationConfig {
  double ground_friction_min = 0.30;  // box-floor Coulomb friction
  double ground_friction_max = 0.50;
  double box_mass_min_kg = 3.6;
  double box_mass_max_kg = 4.4;
  Eigen::Vector2d box_com_offset_max_m{0.03, 0.03};  // |COM offset| along x_O, y_O (z stays at the centre)
  double robot_yaw_max_rad = 5.0 * (M_PI / 180.0);   // initial robot heading in [-max, max]
  double box_yaw_max_rad = 30.0 * (M_PI / 180.0);    // initial box yaw relative to the pushed face, [-max, max]
  double lateral_offset_max_ratio = 1.0;  // robot centre offset along the face, as a fraction of half the face
  double start_gap_max_m = 0.0;  // the robot starts backed off this far at most along its heading, the box ahead
                                 // of it (views from afar, e.g. a calibration's); 0 = in contact
};

// The on-board camera: an ideal pinhole. Its intrinsics are fovy_rad with a centred principal point, or a full K
// given in pixels (fx_px, fy_px, cx_px, cy_px), e.g. the ZED's 1280x720 K = [521.667, 0, 631.222; 0, 521.667, 363.208].
// Image coordinates count from pixel centres, as OpenCV's and ROS's calibrations do: pixel (col c, row r) covers
// [c - 0.5, c + 0.5) x [r - 0.5, r + 0.5), so the image centre is ((W - 1) / 2, (H - 1) / 2).
struct CameraConfig {
  int width_px = 640;
  int height_px = 360;
  // Vertical field of view; the default gives fx = fy = 260.8335 px at 360 rows (the ZED's K scaled to 640x360).
  double fovy_rad = 2.0 * std::atan(180.0 / 260.8335);
  // Each 0 takes the default: fy from fovy_rad and height_px, fx = fy, cx = (width_px - 1) / 2,
  // cy = (height_px - 1) / 2.
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  // fx, fy, cx, cy in px with the defaults applied.
  Eigen::Vector4d intrinsics_px() const;
  // MuJoCo draws square pixels: an fx != fy is drawn this many rows high (height_px * fx / fy, rounded), then
  // resampled to height_px.
  int render_height_px() const;
  // Mounting in the robot frame R: optical centre position and downward pitch of the optical axis.
  Eigen::Vector3d position_R_m{0.20, 0.0, 0.75};
  double pitch_down_rad = 30.0 * M_PI / 180.0;
  // A rigid error of that mount, in the camera frame: the camera sits at T_R_C = (position, pitch) * mount_error,
  // as a real mount sits a few millimetres and a degree off its drawing (what a calibration must find).
  Eigen::Isometry3d mount_error = Eigen::Isometry3d::Identity();
  // Sets mount_error so that the camera sits at T_R_C (e.g. a real robot's calibrated mount).
  void set_mount(const Eigen::Isometry3d& T_R_C);
};

// When an episode ends, and how it is judged (thesis section 4.3). The push is over when the controller says so
// (PushWorld::end_push(), its final control action) and the robot has come to rest, or when the box has arrived, or
// (if settle_s > 0) when the robot has stood still for settle_s; it is a SUCCESS when the box then lies within
// success_radius_m of the goal. Losing contact or running out of time ends it as a failure.
struct EpisodeConfig {
  Eigen::Vector2d goal_xy_m{5.0, 0.0};   // default goal; reset() may override it
  double success_radius_m = 1.0;         // a finished push is a SUCCESS when the box centre is this close to the goal
  double arrival_radius_m = 0.0;         // the push is over as soon as the box centre is this close (0: never)
  double settle_s = 0.0;                 // the push is over when the robot has stood still this long (0: never)
  double contact_lost_s = 1.0;     // CONTACT_LOST when robot and box have not touched for longer than this
  double contact_distance_m = 0.01;      // robot and box count as touching below this gap
  double timeout_s = 30.0;               // TIMEOUT after this long
  Eigen::Vector2d box_start_xy_m{0.0, 0.0};  // box centre at the start of every trial
  PushedFace pushed_face = PushedFace::kLongFace;
};

// Scene content around the push, for perception in a scene more like a lab's: other boxes, bins and poles, walls,
// things that pass between the camera and the box, shadows. Every part is off by default (a world without it is the
// reference scene, bit for bit), and each trial draws its own layout from its seed. Nothing of it touches the robot
// or the box: the objects are seen, not felt, and keep corridor_m away from the push's line.
struct ClutterConfig {
  int boxes = 0;        // boxes of other sizes and textures
  int lookalikes = 0;   // boxes with the pushed box's own model and texture: what could fool a detector
  int cylinders = 0;    // bins, buckets, poles
  int walls = 0;        // textured backdrops around the scene: ahead, left, right, behind (0 to 4)
  int occluders = 0;    // thin things (a cable, an arm) that pass between the camera and the box now and then
  bool shadows = false;           // the sun casts shadows
  std::string textures = "train";  // the texture set the objects' looks are drawn from: "train" or "unseen"
  double corridor_m = 0.9;  // objects keep this far from the line from the box's start to the goal
  double region_m = 3.0;    // ... and lie within this far of it

  bool enabled() const { return boxes + lookalikes + cylinders + walls + occluders > 0 || shadows; }
};

// The presets: "none" (the default scene), "train" (what make_training_data.py renders) and "unseen" (more objects,
// other textures: for evaluation only, never for training). False for another name.
bool clutter_preset(const std::string& name, ClutterConfig* clutter);

struct PushWorldConfig {
  double physics_hz = 600.0;  // steps per simulated second; 600 divides 120 Hz poses and 15 Hz images
  RobotConfig robot;
  BoxConfig box;
  RandomizationConfig randomization;
  CameraConfig camera;
  EpisodeConfig episode;
  ClutterConfig clutter;
  // Folder holding box_texture.png and obj_000001.ply; empty means the project's shared assets
  // (pushflow::find_asset, pushflow/assets.h).
  std::string assets_dir;

  // Ok, or an error naming the first field that is out of range.
  Status validate() const;
  // The file `name` (e.g. "obj_000001.ply"): assets_dir/name when assets_dir is set (whether it exists is the
  // reader's to report), else the shared asset, an error when it is not found.
  Status find_asset(const std::string& name, std::string* path) const;
};

}  // namespace pushflow::sim
