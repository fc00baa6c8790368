#pragma once
// PushWorld: a MuJoCo simulation of a differential-drive robot pushing a box across the floor, one trial at a time.
//
//   PushWorldConfig config;                       // defaults: the reference set-up
//   std::unique_ptr<PushWorld> world;
//   PF_RETURN_IF_ERROR(PushWorld::create(config, &world));
//   world->reset(/*seed=*/42);                    // draws a trial, robot in contact behind the box
//   while (!world->episode().ended()) {
//     world->set_command(0.5, 0.0);               // [v m/s, w rad/s] in the robot frame
//     world->advance_by(0.1);                     // simulated seconds
//   }
//
// Physics. The robot is a planar body (slide x, slide y, hinge yaw) whose velocities are servoed to a set-point that
// follows the command under the velocity and acceleration limits; the lateral velocity is servoed to zero, so it
// moves like a differential drive. It touches only the box, through a flat front bumper. The box is a free body
// sliding on the floor with Coulomb friction, so it slides and turns on the bumper and can be lost.
//
// Time. The world advances in fixed physics steps (config.physics_hz). time_ns() is the simulated time since
// create(); it keeps running across reset(), so a graph clock can follow it. A seed fixes the trial; the same
// seed and the same command sequence give bit-identical states.
//
// Threading: thread-compatible (one thread at a time). Not copyable.

#include <pushflow/planar_pose.h>
#include <sim/world_config.h>
#include <pushflow/status.h>

#include "camera/pinhole_camera.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace pushflow::sim {

// Planar robot state in W: the pose (position of the base origin, heading in [-pi, pi)), forward speed and yaw
// rate.
struct RobotPlanarState : PlanarPose {
  double v = 0, w = 0;
};

// Planar object state in W: the pose (box centre, yaw of x_O in [-pi, pi]) and its rates (velocities in W).
struct ObjectPlanarState : PlanarPose {
  double vx = 0, vy = 0, omega = 0;
};

// The box's push on the robot at one instant: the normal contact forces between them, summed, and the lateral
// position (y_R) of their centre on the bumper; 0 and 0 without contact.
struct BumperLoad {
  double force_n = 0;
  double lateral_m = 0;
};

// What one trial drew.
struct TrialParameters {
  uint64_t seed = 0;
  Eigen::Vector2d goal_xy_m = Eigen::Vector2d::Zero();
  double ground_friction = 0;
  double box_mass_kg = 0;
  Eigen::Vector3d box_com_offset_m = Eigen::Vector3d::Zero();  // in O
  double robot_yaw_rad = 0;         // initial robot heading in W
  double box_yaw_offset_rad = 0;    // initial box yaw relative to the pushed face squarely facing the robot
  double lateral_offset_m = 0;      // robot centre offset along the pushed face (positive: to the robot's left)
  double start_gap_m = 0;           // how far the robot starts backed off from contact, along its heading
};

// kStopped: the robot stopped (the push is over) with the box outside the success radius.
enum class EpisodePhase { kNotStarted, kRunning, kSuccess, kStopped, kContactLost, kTimeout };
const char* to_string(EpisodePhase phase);

struct EpisodeStatus {
  EpisodePhase phase = EpisodePhase::kNotStarted;
  int64_t start_ns = 0;  // world time of reset()
  int64_t end_ns = 0;    // world time the episode ended (when ended())
  int64_t push_end_ns = 0;  // when the push itself ended: the final command, or when the robot came to rest
  std::string detail;    // why it ended, in words
  bool ended() const {
    return phase != EpisodePhase::kNotStarted && phase != EpisodePhase::kRunning;
  }
};

// How set_command() treated a command.
enum class CommandResult {
  kAccepted,
  kClamped,   // a component exceeded its limit and was clamped to it
  kRejected,  // NaN or infinite: ignored, the previous command stays (until the command timeout)
};

class PushWorld {
 public:
  // Builds the MuJoCo model from `config` (validated first). Errors name the bad field or the missing asset file.
  static Status create(const PushWorldConfig& config, std::unique_ptr<PushWorld>* world);
  ~PushWorld();
  PushWorld(const PushWorld&) = delete;
  PushWorld& operator=(const PushWorld&) = delete;

  // Starts a trial: draws the trial parameters from `seed`, places the box at the start and the robot in contact
  // behind the pushed face, zeroes the command. The episode's goal is config.episode.goal_xy_m unless given.
  void reset(uint64_t seed);
  void reset(uint64_t seed, const Eigen::Vector2d& goal_xy_m);
  // Starts a trial with explicit parameters (e.g. from draw_trial(), edited). Values are used as given.
  void reset(const TrialParameters& trial);
  // What reset(seed, goal) would use: the draws of `seed` within config.randomization.
  TrialParameters draw_trial(uint64_t seed, const Eigen::Vector2d& goal_xy_m) const;

  // The command [v, w] in the robot frame, held until the next call or until cmd_timeout_s has passed.
  CommandResult set_command(double v_mps, double w_radps);
  // The controller's final control action: the robot is stopped, and once it is at rest the push is judged.
  void end_push();

  // One physics step; advance_to steps until time_ns() reaches t_ns (to the nearest step), advance_by for dt_s.
  void step();
  void advance_to(int64_t t_ns);
  void advance_by(double dt_s);

  // Places robot and box directly (zero velocity), e.g. to render chosen views. Does not change the episode.
  void teleport(const RobotPlanarState& robot, const ObjectPlanarState& object);
  // The same with the box at any pose T_W_O (tipped, lifted), e.g. to render a recorded view of it.
  void teleport(const RobotPlanarState& robot, const Eigen::Isometry3d& T_W_O);

  int64_t time_ns() const;
  int64_t step_count() const { return step_count_; }
  double physics_hz() const { return config_.physics_hz; }

  RobotPlanarState robot_state() const;
  ObjectPlanarState object_state() const;
  Eigen::Isometry3d T_W_R() const;
  Eigen::Isometry3d T_W_O() const;
  Eigen::Isometry3d T_R_C() const;  // camera (OpenCV axes) in the robot frame
  camera::PinholeCamera intrinsics() const;  // of the rendered images
  // The velocity set-point the base is tracking (after limits, ramps and the command timeout).
  Eigen::Vector2d velocity_setpoint() const { return {setpoint_v_, setpoint_w_}; }

  // Gap between the robot's footprint and the box's, in the floor plane (0 when touching).
  double robot_box_gap_m() const;
  bool in_contact() const { return robot_box_gap_m() < config_.episode.contact_distance_m; }
  // The contact forces between box and robot after the last step (what a base's wheels must push against).
  BumperLoad bumper_load() const;
  const EpisodeStatus& episode() const { return episode_; }
  const TrialParameters& trial() const { return trial_; }
  const PushWorldConfig& config() const { return config_; }

  // For the renderer: the MuJoCo model and data, and the ids it needs.
  const mjModel_* mujoco_model() const { return model_; }
  mjData_* mujoco_data() { return data_; }
  int box_visual_geom_id() const { return box_visual_geom_; }
  int floor_geom_id() const { return floor_geom_; }
  int camera_id() const { return camera_id_; }

 private:
  PushWorld() = default;
  void place(const RobotPlanarState& robot, const Eigen::Vector3d& box_position,
             const Eigen::Quaterniond& box_rotation);
  void apply_trial_physics();
  void place_for_trial();
  void update_setpoint(double dt_s);
  void write_actuator_controls();
  void update_episode();
  // Clutter (config.clutter): each trial's layout from its seed; the occluders follow the robot at each step.
  void place_clutter();
  void move_occluders();

  PushWorldConfig config_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  // Ids into the model, found once at create().
  int robot_body_ = -1, box_body_ = -1, box_visual_geom_ = -1, camera_id_ = -1;
  int robot_qpos_ = -1, robot_qvel_ = -1, box_qpos_ = -1, box_qvel_ = -1;
  int act_x_ = -1, act_y_ = -1, act_yaw_ = -1;
  int floor_geom_ = -1;
  struct ClutterObject {
    int kind;   // ClutterKind
    int mocap;  // index into data->mocap_pos
    int geom;
  };
  std::vector<ClutterObject> clutter_;
  struct OccluderPass {
    double period_s, phase_s, speed_mps, x_m, z_m;  // in the robot frame
  };
  std::vector<OccluderPass> occluder_passes_;  // one per occluder, drawn per trial
  double plain_extent_ = 0;  // with clutter: the model's extent as the plain world's mj_setConst makes it

  int64_t step_count_ = 0;
  TrialParameters trial_;
  EpisodeStatus episode_;
  double command_v_ = 0, command_w_ = 0;
  int64_t command_time_ns_ = 0;
  double setpoint_v_ = 0, setpoint_w_ = 0;
  int64_t last_contact_ns_ = 0;
  int64_t last_moving_ns_ = -1;  // last time the base had a non-zero set-point this trial; -1: not moved yet
  int64_t push_ended_ns_ = -1;   // when end_push() was called this trial; -1: not yet
};

}  // namespace pushflow::sim
