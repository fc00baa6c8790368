#pragma once
// sim_world: the simulated robot, box and camera as a source node (the default robot I/O of pushflow).
//
//   cmd_vel (Control) --> [ sim_world ] --> image, depth, mask (ImageFrame, camera_hz; each frame carries K, T_R_C
//                                           and T_W_C at its time)
//                                      --> robot_pose, robot_state, object_pose_gt, object_state_gt (pose_hz)
//                                      --> odometry (odometry_hz), imu (imu_hz): the base's own sensors, with
//                                           their errors; goal_odom: the goal in the odometry frame
//                                      --> camera_info (once), goal and episode (at each trial's start; the
//                                           episode event again when it ends)
//
// Every tick advances the world to the graph time of the tick (so simulated time equals graph time), publishes what
// is due, then takes the latest cmd_vel as the command for the time until the next tick. The world itself is
// plugins/lib/sim (PushWorld, CameraRenderer); this node only maps parameters and messages.
//
// Example config:
//   node {
//     name: "world" plugin: "sim_world"
//     param { key: "goal" value: "4, 2" }
//     param { key: "render_mask" value: "true" }
//     input { port: "cmd_vel" from: "mppi.cmd_vel" }
//   }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <sim/camera_renderer.h>
#include <sim/degradations.h>
#include <sim/push_world.h>
#include <sim/render_randomization.h>
#include <sim/wheel_odometry.h>

#include "periodic_schedule.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace pushflow::sim_world {

// The node's settings. Parameters bind straight to the fields of the world's own configuration
// (plugins/lib/sim/include/sim/world_config.h, degradations.h, render_randomization.h), whose values are the
// defaults; the rest are the node's own.
struct SimWorldOptions {
  // physics_hz, width, height, goal, ground_friction, box_mass_kg, box_com_offset_m, pushed_face, cmd_timeout_s,
  // v_max_mps, w_max_radps, a_max_mps2, alpha_max_radps2, robot_yaw_max_rad, box_yaw_max_rad,
  // lateral_offset_max_ratio, success_radius_m, arrival_radius_m, settle_s, contact_lost_s, timeout_s, assets_dir.
  sim::PushWorldConfig world;
  sim::ImageDegradationConfig image;      // motion_blur_exposure_s, image_blur_sigma_px, exposure_gain
  sim::RenderRandomizationConfig render;  // floor_tint_*, floor_texrepeat_scale, light_diffuse, ambient_light
  sim::PoseNoiseConfig pose_noise;        // pose_noise_m, pose_noise_yaw_rad
  sim::OdometryConfig odometry;           // odometry_* and gyro_* parameters
  double odometry_hz = 0.0;           // wheel odometry rate, Hz; 0 = none
  double imu_hz = 0.0;                // gyro rate, Hz; 0 = none
  bool odometry_errors = true;        // false: odometry and gyro measure the true motion
  double camera_hz = 15.0;            // image rate, Hz; 0 = no images (no renderer)
  double pose_hz = 120.0;             // pose and state rate (motion capture), Hz
  bool render_depth = false;          // also publish depth
  bool render_mask = false;           // also publish the box mask
  int64_t trial = 0;                  // first trial index (with the graph seed it fixes the initial conditions)
  int64_t episodes = 1;               // trials run back to back
  bool stop_on_episode_end = true;    // after the last trial, ask the graph to stop
  std::vector<double> image_noise_sigma{image.noise_sigma_min};  // grey levels: one sigma or [min, max]
  double light_cone_rad = 0.0;  // sun direction within this angle of straight down, rad (render has degrees)
  std::vector<double> camera_mount_error;  // x, y, z, qw, qx, qy, qz (world.camera.mount_error); empty = none
  std::vector<double> T_O_M;               // the box's motion-capture marker in its model frame; empty = identity
  // Scene clutter: a preset (world.clutter from sim::clutter_preset), each count overriding it unless -1.
  std::string clutter = "none";
  int64_t clutter_boxes = -1, clutter_lookalikes = -1, clutter_cylinders = -1, clutter_walls = -1,
          clutter_occluders = -1;
};

class SimWorldNode : public Node {
 public:
  SimWorldNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  Status build_image_config(sim::ImageDegradationConfig* image, sim::RenderRandomizationConfig* render) const;
  void start_trial(ProcessContext& ctx);
  void publish_poses(ProcessContext& ctx);
  void publish_odometry(ProcessContext& ctx);
  void publish_imu(ProcessContext& ctx);
  Status publish_images(ProcessContext& ctx);
  void handle_episode_end(ProcessContext& ctx);
  void take_command(ProcessContext& ctx);

  SimWorldOptions options_;
  // Ports.
  InputPort<msg::Control> cmd_vel_;
  OutputPort<ImageFrame> image_, depth_, mask_;
  OutputPort<msg::Pose> robot_pose_, object_pose_gt_, object_marker_pose_, goal_, goal_odom_;
  OutputPort<msg::Odometry> odometry_;
  OutputPort<msg::Imu> imu_;
  OutputPort<msg::RobotState> robot_state_;
  OutputPort<msg::ObjectState> object_state_gt_;
  OutputPort<msg::CameraInfo> camera_info_;
  OutputPort<msg::EpisodeEvent> episode_;

  // Run state (from open()).
  std::unique_ptr<sim::PushWorld> world_;
  Eigen::Isometry3d T_O_M_ = Eigen::Isometry3d::Identity();
  std::unique_ptr<sim::CameraRenderer> renderer_;
  std::optional<sim::ImageDegrader> image_degrader_;
  std::optional<sim::RenderRandomizer> render_randomizer_;
  std::optional<sim::PoseNoise> pose_noise_;
  std::optional<PeriodicSchedule> pose_schedule_, camera_schedule_, odometry_schedule_, imu_schedule_;
  // The trial's base sensors (from start_trial()): the odometry frame is the robot's pose at the trial's start.
  sim::OdometryConfig odometry_config_;  // options_.odometry, or with odometry_errors false the same without errors
  std::optional<sim::WheelOdometry> wheel_odometry_;
  std::optional<sim::YawRateGyro> gyro_;
  int64_t last_odometry_ns_ = 0;
  sim::RobotPlanarState last_odometry_truth_;  // the true robot at the last odometry tick
  uint64_t graph_seed_ = 0;
  int64_t trial_index_ = 0, episodes_done_ = 0;
  bool first_tick_ = true, trial_over_ = false;
  int64_t bad_commands_ = 0;
};

}  // namespace pushflow::sim_world
