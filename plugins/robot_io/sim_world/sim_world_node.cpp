#include "sim_world_node.h"

#include "sim_world_messages.h"

#include <sim/seeded_random.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace pushflow::sim_world {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kLightConeMaxRad = 80 * kDegToRad;  // the renderer's largest cone

// A transform parameter x, y, z, qw, qx, qy, qz; empty leaves `T` as it is (identity).
Status rigid_transform_param(const char* name, const std::vector<double>& v, Eigen::Isometry3d* T) {
  if (v.empty()) return Status::Ok();
  PF_CHECK(v.size() == 7) << "parameter '" << name << "' needs 7 numbers (x, y, z, qw, qx, qy, qz), it has "
                          << v.size();
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  PF_CHECK(std::abs(q.norm() - 1.0) < 1e-3)
      << "parameter '" << name << "' has a quaternion of norm " << q.norm() << ", not a rotation";
  T->linear() = q.normalized().toRotationMatrix();
  T->translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return Status::Ok();
}

}  // namespace

SimWorldNode::SimWorldNode() {
  declare_source();
  cmd_vel_ = declare_input<msg::Control>("cmd_vel",
                                         "velocity command [v m/s, w rad/s] in the robot frame; held until the next, "
                                         "zeroed after cmd_timeout_s",
                                         InputWiring::exact().optional());
  image_ = declare_output<ImageFrame>("image", "camera image, CV_8UC3 RGB, with K, T_R_C and T_W_C; camera_hz");
  depth_ = declare_output<ImageFrame>("depth", "CV_32FC1 metres along z_C, 0 = no hit; with render_depth");
  mask_ = declare_output<ImageFrame>("mask", "CV_8UC1, 255 where the box is visible; with render_mask");
  robot_pose_ = declare_output<msg::Pose>("robot_pose", "T_W_R (motion capture); pose_hz");
  robot_state_ = declare_output<msg::RobotState>("robot_state", "planar robot state in W; pose_hz");
  object_pose_gt_ = declare_output<msg::Pose>("object_pose_gt", "T_W_O, ground truth (motion capture); pose_hz");
  object_state_gt_ = declare_output<msg::ObjectState>("object_state_gt", "planar box state in W, velocities in W");
  object_marker_pose_ = declare_output<msg::Pose>(
      "object_marker_pose", "T_W_M = T_W_O T_O_M: the box's marker frame, as motion capture reports a box whose "
                            "markers are not its model frame (T_O_M); pose_hz");
  camera_info_ = declare_output<msg::CameraInfo>("camera_info", "K and T_R_C, once at start");
  goal_ = declare_output<msg::Pose>("goal", "the trial's goal of the box centre in W (x, y; identity rotation), "
                                             "at the start of each trial: wire it to the controller's goal_pose");
  goal_odom_ = declare_output<msg::Pose>("goal_odom",
                                         "the trial's goal in the odometry frame (odom, the robot's start pose): "
                                         "the goal as a user without motion capture gives it; with odometry_hz");
  odometry_ = declare_output<msg::Odometry>("odometry",
                                            "wheel odometry T_odom_R and (v, w), with the error model; odometry_hz");
  imu_ = declare_output<msg::Imu>("imu", "gyro yaw rate (angular_velocity.z, rad/s) with bias and noise; imu_hz");
  episode_ = declare_output<msg::EpisodeEvent>("episode",
                                               "START at each trial, then SUCCESS / STOPPED / CONTACT_LOST / TIMEOUT");

  SimWorldOptions& o = options_;
  sim::PushWorldConfig& w = o.world;
  sim::RandomizationConfig& z = w.randomization;
  bind_param("camera_hz", &o.camera_hz, "image rate, Hz; 0 = no images", {0, 120});
  bind_param("pose_hz", &o.pose_hz, "pose and state rate (motion capture), Hz", {1, 1000});
  // The base's velocity servo needs 5 steps per time constant (sim::PushWorldConfig::validate): that is the least.
  bind_param("physics_hz", &w.physics_hz,
             "physics steps per second; a multiple of pose_hz and camera_hz keeps the world exactly on graph time",
             {5.0 / w.robot.velocity_time_constant_s, 10000});
  bind_param("width", &w.camera.width_px, "image width, px", {16, 4096});
  bind_param("height", &w.camera.height_px, "image height, px (unless fy_px is set, fy = height/2 / tan(fovy/2))",
             {16, 4096});
  bind_param("fx_px", &w.camera.fx_px, "focal length along x, px; 0 = fy", {0, 100000});
  bind_param("fy_px", &w.camera.fy_px, "focal length along y, px; 0 = from the ZED's field of view and height",
             {0, 100000});
  bind_param("cx_px", &w.camera.cx_px, "principal point x, px, from pixel centres as OpenCV; 0 = (width-1)/2",
             {0, 4096});
  bind_param("cy_px", &w.camera.cy_px, "principal point y, px (as cx_px); 0 = (height-1)/2", {0, 4096});
  bind_param("render_depth", &o.render_depth, "also publish depth");
  bind_param("render_mask", &o.render_mask, "also publish the box mask");
  bind_param("goal", &w.episode.goal_xy_m, "goal of the box centre in W: x, y (m)", {-100, 100});
  bind_param("trial", &o.trial, "trial index: with the graph seed it fixes the initial conditions", {0, 1e12});
  bind_param("episodes", &o.episodes, "trials run one after another (trial, trial + 1, ...)", {1, 1e6});
  bind_range("ground_friction", &z.ground_friction_min, &z.ground_friction_max,
             "box-floor friction range [min, max], drawn per trial", {0, 2});
  bind_range("box_mass_kg", &z.box_mass_min_kg, &z.box_mass_max_kg, "box mass range [min, max], kg", {0.1, 100});
  bind_param("box_com_offset_m", &z.box_com_offset_max_m, "largest |COM offset| along x_O, y_O, m (uniform in +-)",
             {0, 0.16});
  bind_param("robot_yaw_max_rad", &z.robot_yaw_max_rad, "initial robot heading drawn in +-, rad", {0, M_PI / 4});
  bind_param("box_yaw_max_rad", &z.box_yaw_max_rad, "initial box yaw drawn in +- (0 = face square), rad",
             {0, M_PI / 3});
  bind_param("lateral_offset_max_ratio", &z.lateral_offset_max_ratio,
             "robot offset along the pushed face drawn in +- ratio * face/2", {0, 1});
  bind_param("start_gap_max_m", &z.start_gap_max_m,
             "the robot starts backed off from the box up to this far along its heading, drawn per trial (views of "
             "the box from afar, e.g. for a calibration; a trial without contact ends after contact_lost_s); "
             "0 = in contact, m",
             {0, 5});
  bind_choice("pushed_face", &w.episode.pushed_face,
              {{"long", sim::PushedFace::kLongFace}, {"short", sim::PushedFace::kShortFace}},
              "face the robot starts behind: the one along x_O (long: 0.49 m on the shipped box) or y_O (short)");
  bind_param("cmd_timeout_s", &w.robot.cmd_timeout_s, "robot stops when no command arrives for this long, s",
             {0.01, 60});
  bind_param("v_max_mps", &w.robot.v_max_mps, "|v| limit, m/s (larger commands are clamped)", {0.01, 5});
  bind_param("w_max_radps", &w.robot.w_max_radps, "|w| limit, rad/s", {0.01, 10});
  bind_param("a_max_mps2", &w.robot.a_max_mps2, "|dv/dt| limit, m/s^2", {0.01, 50});
  bind_param("alpha_max_radps2", &w.robot.alpha_max_radps2, "|dw/dt| limit, rad/s^2", {0.01, 100});
  bind_param("success_radius_m", &w.episode.success_radius_m,
             "a finished push is a SUCCESS with the box centre this near the goal, m", {0, 100});
  bind_param("arrival_radius_m", &w.episode.arrival_radius_m,
             "the push is finished once the box centre is this near the goal, m; 0 = never", {0, 100});
  bind_param("settle_s", &w.episode.settle_s,
             "the push is finished when the robot has stood still this long after moving; 0 = never, s", {0, 1000});
  bind_param("contact_lost_s", &w.episode.contact_lost_s, "CONTACT_LOST after this long without contact, s",
             {0.01, 1000});
  bind_param("timeout_s", &w.episode.timeout_s, "TIMEOUT after this long, s", {0.1, 1e5});
  bind_param("stop_on_episode_end", &o.stop_on_episode_end,
             "after the last trial ends, ask the graph to stop (otherwise the world keeps running)");
  bind_param("image_noise_sigma", &o.image_noise_sigma,
             "Gaussian pixel noise sigma, grey levels: one value, or [min, max] drawn per image", {0, 100});
  bind_param("motion_blur_exposure_s", &o.image.motion_blur_exposure_s,
             "shutter time for rotational motion blur, s; 0 = off", {0, 0.1});
  bind_range("image_blur_sigma_px", &o.image.blur_sigma_min_px, &o.image.blur_sigma_max_px,
             "Gaussian (defocus) blur sigma range [min, max] drawn per image, px; 0 = none", {0, 10});
  bind_range("exposure_gain", &o.image.exposure_gain_min, &o.image.exposure_gain_max,
             "per-frame brightness gain range [min, max]", {0.01, 4});
  bind_range("floor_tint_brightness", &o.render.floor_tint_brightness,
             "floor tint brightness (HSV value) range [min, max] drawn per image; the tint multiplies the floor "
             "texture",
             {0, 1});
  bind_range("floor_tint_saturation", &o.render.floor_tint_saturation,
             "floor tint saturation range [min, max] per image (hue is uniform); 0 = grey", {0, 1});
  bind_range("floor_texrepeat_scale", &o.render.floor_texrepeat_scale,
             "floor checker repeat scale range [min, max] per image: 2 = squares half as large", {0.05, 20});
  bind_param("light_cone_rad", &o.light_cone_rad,
             "sun direction drawn per image within this angle of straight down, rad; 0 = the model's fixed direction "
             "(0.3, 0.2, -1)",
             {0, kLightConeMaxRad});
  bind_range("light_diffuse", &o.render.light_diffuse,
             "sun diffuse intensity range [min, max] drawn per image; unset = the model's 0.45", {0, 1});
  bind_range("ambient_light", &o.render.ambient_light,
             "ambient (headlight) intensity range [min, max] drawn per image; unset = the model's 0.35", {0, 1});
  bind_param("pose_noise_m", &o.pose_noise.position_sigma_m, "motion-capture position noise (sigma, x and y), m",
             {0, 1});
  bind_param("pose_noise_yaw_rad", &o.pose_noise.yaw_sigma_rad, "motion-capture yaw noise (sigma), rad", {0, 1});
  sim::OdometryConfig& d = o.odometry;
  bind_param("odometry_hz", &o.odometry_hz, "wheel odometry rate, Hz; 0 = none (Husky: 50)", {0, 1000});
  bind_param("imu_hz", &o.imu_hz, "gyro rate, Hz; 0 = none", {0, 1000});
  bind_param("odometry_errors", &o.odometry_errors,
             "false: odometry and gyro measure the true motion (the error model below off)");
  bind_param("odometry_track_m", &d.track_m, "wheel track, m", {0.05, 5});
  bind_param("odometry_track_multiplier", &d.track_multiplier,
             "effective / geometric track of the skid-steer base, as the odometry assumes it", {1, 5});
  bind_param("odometry_side_scale_sigma", &d.side_scale_sigma,
             "wheel radius error per side, drawn per trial (sigma, fraction)", {0, 0.1});
  bind_param("odometry_skid_track_sigma", &d.skid_track_sigma,
             "true effective track against the assumed one, drawn per trial (sigma, fraction): turns measured wrong",
             {0, 0.3});
  bind_param("odometry_load_slip_per_n", &d.load_slip_per_n,
             "wheel slip ratio of a side per newton of bumper load it carries", {0, 0.1});
  bind_param("odometry_turn_slip_per_radps", &d.turn_slip_per_radps, "wheel slip ratio per rad/s of yaw rate",
             {0, 1});
  bind_param("odometry_speed_noise_mps", &d.speed_noise_mps, "white noise on each side's speed (sigma), m/s",
             {0, 1});
  bind_param("gyro_bias_sigma_radps", &d.gyro_bias_sigma_radps, "gyro bias drawn per trial (sigma), rad/s", {0, 1});
  bind_param("gyro_noise_radps", &d.gyro_noise_radps, "white gyro noise per reading (sigma), rad/s", {0, 1});
  bind_param("camera_mount_error", &o.camera_mount_error,
             "a rigid error of the camera mount in the camera frame, x, y, z (m), qw, qx, qy, qz: the camera sits "
             "at the nominal T_R_C times it, as a real mount sits off its drawing; the frames carry the true T_R_C; "
             "empty = none");
  bind_param("T_O_M", &o.T_O_M,
             "the box's motion-capture marker frame in its model frame, x, y, z (m), qw, qx, qy, qz (for "
             "object_marker_pose); empty = identity");
  bind_choice("clutter", &o.clutter, {"none", "train", "unseen"},
              "scene clutter, drawn per trial, seen but not touched: none; train (4 boxes, 1 box like the pushed "
              "one, 3 cylinders, 2 walls, 1 occluder passing before the camera, shadows; make_training_data.py's); "
              "unseen (5, 2, 4, 3, 2, shadows, other textures: for evaluation only)");
  for (auto [name, field, what] : {std::tuple{"clutter_boxes", &o.clutter_boxes, "boxes of other sizes and looks"},
                                   std::tuple{"clutter_lookalikes", &o.clutter_lookalikes,
                                              "boxes with the pushed box's model and texture"},
                                   std::tuple{"clutter_cylinders", &o.clutter_cylinders, "cylinders (bins, poles)"},
                                   std::tuple{"clutter_occluders", &o.clutter_occluders,
                                              "thin things passing between the camera and the box"}})
    bind_param(name, field, std::string(what) + " in the scene; -1 = the clutter preset's", {-1, 50});
  bind_param("clutter_walls", &o.clutter_walls, "textured walls around the scene (0 to 4); -1 = the clutter preset's",
             {-1, 4});
  bind_param("assets_dir", &w.assets_dir,
             "folder with box_texture.png and obj_000001.ply for the simulated box only; empty = the shared assets "
             "($PUSHFLOW_ASSETS_DIR first), which the estimators read too");
}

// The image and render configurations: the bound fields, plus the two parameters that are not one field each:
// image_noise_sigma, one sigma or a range, and light_cone_rad, which the renderer takes in degrees.
Status SimWorldNode::build_image_config(sim::ImageDegradationConfig* image,
                                        sim::RenderRandomizationConfig* render) const {
  *image = options_.image;
  const std::vector<double>& noise = options_.image_noise_sigma;
  PF_CHECK(noise.size() == 1 || (noise.size() == 2 && noise[0] <= noise[1]))
      << "parameter 'image_noise_sigma' must be one sigma or a range min,max with min <= max, got "
      << noise.size() << " numbers";
  image->noise_sigma_min = noise.front();
  image->noise_sigma_max = noise.back();
  PF_RETURN_IF_ERROR(image->validate());

  *render = options_.render;
  PF_CHECK(options_.light_cone_rad >= 0 && options_.light_cone_rad <= kLightConeMaxRad)
      << "parameter 'light_cone_rad' must be in [0, " << kLightConeMaxRad << "] rad, got " << options_.light_cone_rad;
  render->light_cone_deg = options_.light_cone_rad / kDegToRad;
  const Status valid = render->validate();
  PF_CHECK(valid.ok()) << "parameter " << valid.message();
  return Status::Ok();
}

Status SimWorldNode::open(Context& ctx) {
  sim::PushWorldConfig config = options_.world;
  PF_RETURN_IF_ERROR(rigid_transform_param("camera_mount_error", options_.camera_mount_error,
                                           &config.camera.mount_error));
  PF_RETURN_IF_ERROR(rigid_transform_param("T_O_M", options_.T_O_M, &T_O_M_));
  PUSHFLOW_DEMAND(sim::clutter_preset(options_.clutter, &config.clutter));  // the parameter's choices
  for (auto [count, field] : {std::pair{options_.clutter_boxes, &config.clutter.boxes},
                              std::pair{options_.clutter_lookalikes, &config.clutter.lookalikes},
                              std::pair{options_.clutter_cylinders, &config.clutter.cylinders},
                              std::pair{options_.clutter_walls, &config.clutter.walls},
                              std::pair{options_.clutter_occluders, &config.clutter.occluders}})
    if (count >= 0) *field = static_cast<int>(count);
  PF_RETURN_IF_ERROR(config.validate());
  sim::ImageDegradationConfig image;
  sim::RenderRandomizationConfig render;
  PF_RETURN_IF_ERROR(build_image_config(&image, &render));
  PF_RETURN_IF_ERROR(sim::PushWorld::create(config, &world_));
  const double camera_hz = options_.camera_hz, pose_hz = options_.pose_hz;
  if (camera_hz > 0) PF_RETURN_IF_ERROR(sim::CameraRenderer::create(*world_, &renderer_));
  for (double hz : {camera_hz, pose_hz, options_.odometry_hz, options_.imu_hz}) {
    const double steps = config.physics_hz / hz;
    if (hz > 0 && std::abs(steps - std::round(steps)) > 1e-9)
      ctx.log().warn("{} Hz is not a whole number of physics steps at {} Hz: the world lags graph time by up to half "
                     "a step",
                     hz, config.physics_hz);
  }
  PF_RETURN_IF_ERROR(options_.odometry.validate());
  odometry_config_ = options_.odometry_errors ? options_.odometry : options_.odometry.without_errors();
  pose_schedule_.emplace(pose_hz);
  camera_schedule_.emplace(camera_hz);
  odometry_schedule_.emplace(options_.odometry_hz);
  imu_schedule_.emplace(options_.imu_hz);

  graph_seed_ = ctx.seed();
  image_degrader_.reset();
  render_randomizer_.reset();
  if (image.enabled()) image_degrader_.emplace(image, sim::mix_seed(graph_seed_, 0x1111));
  if (render.enabled()) render_randomizer_.emplace(render, sim::mix_seed(graph_seed_, 0x3333));
  PF_RETURN_IF_ERROR(options_.pose_noise.validate());
  pose_noise_.reset();
  if (options_.pose_noise.enabled()) pose_noise_.emplace(options_.pose_noise, sim::mix_seed(graph_seed_, 0x2222));

  trial_index_ = options_.trial;
  episodes_done_ = 0;
  first_tick_ = true;
  trial_over_ = false;
  bad_commands_ = 0;
  return Status::Ok();
}

void SimWorldNode::start_trial(ProcessContext& ctx) {
  const uint64_t seed = sim::mix_seed(graph_seed_, static_cast<uint64_t>(trial_index_));
  world_->reset(seed);
  trial_over_ = false;
  const sim::TrialParameters& t = world_->trial();
  msg::EpisodeEvent e;
  e.set_kind(msg::EpisodeEvent::START);
  char detail[256];
  std::snprintf(detail, sizeof(detail),
                "trial %lld seed %llu goal (%.2f, %.2f) friction %.3f mass %.3f kg com (%.3f, %.3f) m robot yaw %.2f "
                "deg box yaw %+.2f deg offset %+.3f m",
                static_cast<long long>(trial_index_), static_cast<unsigned long long>(seed), t.goal_xy_m.x(),
                t.goal_xy_m.y(), t.ground_friction, t.box_mass_kg, t.box_com_offset_m.x(), t.box_com_offset_m.y(),
                t.robot_yaw_rad / kDegToRad, t.box_yaw_offset_rad / kDegToRad, t.lateral_offset_m);
  e.set_detail(detail);
  ctx.log().info("START {}", detail);
  ctx.emit(episode_, std::move(e));
  Eigen::Isometry3d T_W_goal = Eigen::Isometry3d::Identity();
  T_W_goal.translation() << t.goal_xy_m.x(), t.goal_xy_m.y(), 0.0;
  ctx.emit(goal_, pose_to_msg(T_W_goal, ctx.now_ns(), frames::kWorld, "goal"));
  // The base's sensors start with the trial: the odometry frame is where the robot stands now.
  last_odometry_ns_ = ctx.now_ns();
  last_odometry_truth_ = world_->robot_state();
  wheel_odometry_.emplace(odometry_config_, sim::mix_seed(seed, 0x4444));
  gyro_.emplace(odometry_config_, sim::mix_seed(seed, 0x5555));
  if (options_.odometry_hz > 0) {
    Eigen::Isometry3d T_odom_goal = Eigen::Isometry3d::Identity();
    T_odom_goal.translation() = world_->T_W_R().inverse() * T_W_goal.translation();
    T_odom_goal.translation().z() = 0.0;
    ctx.emit(goal_odom_, pose_to_msg(T_odom_goal, ctx.now_ns(), frames::kOdom, "goal"));
  }
}

Status SimWorldNode::process(ProcessContext& ctx) {
  const int64_t now = ctx.now_ns();
  world_->advance_to(now);
  if (first_tick_) {
    first_tick_ = false;
    ctx.emit(camera_info_, to_camera_info_msg(world_->intrinsics(), world_->T_R_C(), now));
    start_trial(ctx);
  } else if (!trial_over_ && world_->episode().ended()) {
    handle_episode_end(ctx);
  }
  Status status;
  if (pose_schedule_->take_if_due(now)) publish_poses(ctx);
  if (camera_schedule_->take_if_due(now)) status = publish_images(ctx);
  if (odometry_schedule_->take_if_due(now)) publish_odometry(ctx);
  if (imu_schedule_->take_if_due(now)) publish_imu(ctx);
  take_command(ctx);
  ctx.schedule_tick(std::min({pose_schedule_->next_ns(), camera_schedule_->next_ns(), odometry_schedule_->next_ns(),
                              imu_schedule_->next_ns()}));
  return status;
}

void SimWorldNode::handle_episode_end(ProcessContext& ctx) {
  trial_over_ = true;
  ++episodes_done_;
  const sim::EpisodeStatus& status = world_->episode();
  msg::EpisodeEvent e;
  switch (status.phase) {
    case sim::EpisodePhase::kSuccess: e.set_kind(msg::EpisodeEvent::SUCCESS); break;
    case sim::EpisodePhase::kStopped: e.set_kind(msg::EpisodeEvent::STOPPED); break;
    case sim::EpisodePhase::kContactLost: e.set_kind(msg::EpisodeEvent::CONTACT_LOST); break;
    default: e.set_kind(msg::EpisodeEvent::TIMEOUT); break;
  }
  char detail[320];
  std::snprintf(detail, sizeof(detail), "trial %lld %s at t = %.3f s (%.3f s into the trial): %s",
                static_cast<long long>(trial_index_), sim::to_string(status.phase), status.end_ns * 1e-9,
                (status.end_ns - status.start_ns) * 1e-9, status.detail.c_str());
  e.set_detail(detail);
  ctx.log().info("{}", detail);
  ctx.emit(episode_, std::move(e));
  // Figures that `pushflow run --trials N` averages over trials.
  const sim::ObjectPlanarState box = world_->object_state();
  ctx.record_metric("success", status.phase == sim::EpisodePhase::kSuccess ? 1.0 : 0.0);
  ctx.record_metric("final_goal_distance_m", (Eigen::Vector2d(box.x, box.y) - world_->trial().goal_xy_m).norm());
  ctx.record_metric("episode_duration_s", (status.push_end_ns - status.start_ns) * 1e-9);
  if (episodes_done_ < options_.episodes) {
    ++trial_index_;
    start_trial(ctx);
  } else if (options_.stop_on_episode_end) {
    ctx.request_stop(detail);
  }
}

void SimWorldNode::publish_poses(ProcessContext& ctx) {
  const int64_t now = ctx.now_ns();
  sim::RobotPlanarState robot = world_->robot_state();
  sim::ObjectPlanarState object = world_->object_state();
  Eigen::Isometry3d T_W_R = world_->T_W_R(), T_W_O = world_->T_W_O();
  if (pose_noise_) {
    pose_noise_->apply(&robot);
    pose_noise_->apply(&object);
    T_W_R = sim::with_planar_pose(T_W_R, robot.x, robot.y, robot.theta);
    T_W_O = sim::with_planar_pose(T_W_O, object.x, object.y, object.theta);
  }
  ctx.emit(robot_pose_, pose_to_msg(T_W_R, now, frames::kWorld, frames::kRobot));
  ctx.emit(robot_state_, to_robot_state_msg(robot, now));
  ctx.emit(object_pose_gt_, pose_to_msg(T_W_O, now, frames::kWorld, frames::kObject));
  ctx.emit(object_marker_pose_, pose_to_msg(T_W_O * T_O_M_, now, frames::kWorld, "M"));
  ctx.emit(object_state_gt_, to_object_state_msg(object, now));
}

// The odometry measures the base's motion since its last tick (the encoders count what the wheels turned in between)
// and integrates it, as a base's controller does at its own rate.
void SimWorldNode::publish_odometry(ProcessContext& ctx) {
  const int64_t now = ctx.now_ns();
  const double dt_s = static_cast<double>(now - last_odometry_ns_) * 1e-9;
  last_odometry_ns_ = now;
  const sim::RobotPlanarState robot = world_->robot_state();
  sim::RobotPlanarState motion = robot;  // the first sample of a trial: no interval, at rest
  motion.v = motion.w = 0;
  if (dt_s > 0) motion = sim::interval_motion(last_odometry_truth_, robot, dt_s);
  last_odometry_truth_ = robot;
  const sim::OdometrySample& s = wheel_odometry_->update(motion, world_->bumper_load(), dt_s);
  ctx.emit(odometry_, to_odometry_msg(s, odometry_config_, now));
}

void SimWorldNode::publish_imu(ProcessContext& ctx) {
  ctx.emit(imu_, to_imu_msg(gyro_->measure(world_->robot_state().w), odometry_config_, ctx.now_ns()));
}

Status SimWorldNode::publish_images(ProcessContext& ctx) {
  if (!renderer_) return Status::Ok();
  const int64_t now = ctx.now_ns();
  sim::RenderRequest request;
  request.depth = options_.render_depth;
  request.mask = options_.render_mask;
  // Drawn for every image, whichever ports are connected, so a seed gives the same looks in every graph.
  sim::SceneAppearance appearance;
  if (render_randomizer_) {
    appearance = render_randomizer_->draw();
    request.appearance = &appearance;
  }
  sim::RenderedFrame frame;
  PF_RETURN_IF_ERROR(renderer_->render(*world_, request, &frame));
  if (image_degrader_) image_degrader_->apply(&frame.rgb, world_->robot_state().w, world_->intrinsics().fx);
  // The frame carries its camera: K, T_R_C, and T_W_C from the robot's true pose at the frame's time, read back from
  // its message as camera_pose reads a robot_pose stream, so that a recorded run replays to the same bits.
  msg::CameraInfo camera = to_camera_info_msg(world_->intrinsics(), world_->T_R_C(), now);
  const msg::Pose T_W_R = pose_to_msg(world_->T_W_R(), now, frames::kWorld, frames::kRobot);
  PF_RETURN_IF_ERROR(stamp_camera_pose(pose_from_msg(T_W_R), now, &camera));
  ctx.emit(image_, ImageFrame{frame.rgb, camera});
  if (request.depth) ctx.emit(depth_, ImageFrame{frame.depth, camera});
  if (request.mask) ctx.emit(mask_, ImageFrame{frame.mask, camera});
  return Status::Ok();
}

void SimWorldNode::take_command(ProcessContext& ctx) {
  if (!ctx.is_new(cmd_vel_)) return;  // nothing new (or nothing yet): the world holds the last command
  const msg::Control* cmd = ctx.input(cmd_vel_);
  if (cmd->final()) {
    world_->end_push();
    return;
  }
  const sim::CommandResult result = world_->set_command(cmd->v(), cmd->w());
  if (result == sim::CommandResult::kAccepted) return;
  // Warn about the first few bad commands, then every 100th, so a misbehaving controller cannot flood the log.
  ++bad_commands_;
  if (bad_commands_ <= 5 || bad_commands_ % 100 == 0) {
    ctx.log().warn("cmd_vel (v = {}, w = {}) at {} ns {} ({} so far)", cmd->v(), cmd->w(),
                   ctx.input_stamp_ns(cmd_vel_).value_or(-1),
                   result == sim::CommandResult::kRejected ? "is not finite: ignored" : "exceeds the limits: clamped",
                   bad_commands_);
  }
}

Status SimWorldNode::close(Context&) {
  renderer_.reset();
  world_.reset();
  return Status::Ok();
}

}  // namespace pushflow::sim_world
