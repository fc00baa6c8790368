#pragma once
// sim_world: the simulated robot, box and camera as a source node (the default robot I/O of pushflow).
//
//   cmd_vel (Control) --> [ sim_world ] --> image, depth, mask (ImageFrame, camera_hz)
//                                      --> robot_pose, robot_state, object_pose_gt, object_state_gt (pose_hz)
//                                      --> camera_info (once), episode (START and how it ended)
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
#include <pushflow/sim/camera_renderer.h>
#include <pushflow/sim/degradations.h>
#include <pushflow/sim/push_world.h>
#include <pushflow/sim/render_randomization.h>

#include "periodic_schedule.h"

#include <memory>
#include <optional>

namespace pushflow::sim_world {

class SimWorldNode : public Node {
 public:
  SimWorldNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  Status build_config(Context& ctx, sim::PushWorldConfig* config) const;
  Status build_image_config(Context& ctx, sim::ImageDegradationConfig* image,
                            sim::RenderRandomizationConfig* render) const;
  void start_trial(ProcessContext& ctx);
  void publish_poses(ProcessContext& ctx);
  Status publish_images(ProcessContext& ctx);
  void handle_episode_end(ProcessContext& ctx);
  void take_command(ProcessContext& ctx);

  // Ports.
  InputPort<msg::Control> cmd_vel_;
  OutputPort<ImageFrame> image_, depth_, mask_;
  OutputPort<msg::Pose> robot_pose_, object_pose_gt_;
  OutputPort<msg::RobotState> robot_state_;
  OutputPort<msg::ObjectState> object_state_gt_;
  OutputPort<msg::CameraInfo> camera_info_;
  OutputPort<msg::EpisodeEvent> episode_;
  // Parameters.
  Param<double> camera_hz_, pose_hz_, physics_hz_;
  Param<int64_t> width_, height_;
  Param<bool> render_depth_, render_mask_;
  Param<std::vector<double>> goal_;
  Param<int64_t> trial_, episodes_;
  Param<std::vector<double>> ground_friction_, box_mass_kg_, box_com_offset_m_, exposure_gain_;
  Param<double> robot_yaw_deg_, box_yaw_deg_, lateral_offset_ratio_;
  Param<std::string> pushed_face_;
  Param<double> cmd_timeout_s_, max_v_, max_w_, max_accel_, max_ang_accel_;
  Param<double> success_radius_m_, arrival_radius_m_, settle_s_, contact_lost_s_, timeout_s_;
  Param<bool> stop_on_episode_end_;
  Param<std::vector<double>> image_noise_sigma_, image_blur_sigma_px_;
  Param<double> motion_blur_exposure_s_, pose_noise_m_, pose_noise_yaw_rad_;
  Param<std::vector<double>> floor_tint_brightness_, floor_tint_saturation_, floor_texrepeat_scale_;
  Param<std::vector<double>> light_diffuse_, ambient_light_;
  Param<double> light_cone_deg_;
  Param<std::string> assets_dir_;

  // Run state (from open()).
  std::unique_ptr<sim::PushWorld> world_;
  std::unique_ptr<sim::CameraRenderer> renderer_;
  std::optional<sim::ImageDegrader> image_degrader_;
  std::optional<sim::RenderRandomizer> render_randomizer_;
  std::optional<sim::PoseNoise> pose_noise_;
  std::optional<PeriodicSchedule> pose_schedule_, camera_schedule_;
  uint64_t graph_seed_ = 0;
  int64_t trial_index_ = 0, episodes_done_ = 0;
  bool first_tick_ = true, trial_over_ = false;
  // Identity of the last cmd_vel packet taken: its address and stamp (an address alone can be reused by a later
  // packet once the earlier one is freed).
  const void* last_command_ = nullptr;
  int64_t last_command_stamp_ns_ = -1;
  int64_t bad_commands_ = 0;
};

}  // namespace pushflow::sim_world
