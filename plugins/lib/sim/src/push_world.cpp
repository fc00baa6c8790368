#include <sim/push_world.h>

#include <sim/box_model.h>
#include <sim/seeded_random.h>

#include "initial_placement.h"
#include "mjcf_builder.h"
#include "planar_geometry.h"

#include <mujoco/mujoco.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <unistd.h>

namespace pushflow::sim {
namespace {

// The robot is placed this far behind the box: closer than contact_distance_m (so it counts as touching) but
// without overlap (so the first step sees no penetration).
constexpr double kStartGapM = 0.0005;

// MuJoCo 2.2's box-box test sometimes reports a corner of the box meeting the bumper at an angle as a contact tens
// of centimetres deep (0.85 m seen), and the solver then fires the box away at metres per second (on a few
// randomized starts, and now and then while pushing). Real penetrations at 600 Hz stay within millimetres, so the
// guard drops box-box contacts deeper than this; the true contact is found again on the next steps.
constexpr mjtNum kMaxBoxBoxPenetrationM = 0.02;
mjfCollision mujoco_box_box = nullptr;

int box_box_without_false_depths(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const int found = mujoco_box_box(m, d, con, g1, g2, margin);
  int kept = 0;
  for (int i = 0; i < found; ++i) {
    if (con[i].dist > -kMaxBoxBoxPenetrationM) con[kept++] = con[i];
  }
  return kept;
}

// MuJoCo's collision table is process-wide, so the guard is installed once, for every world.
void install_box_box_guard() {
  static std::once_flag once;
  std::call_once(once, [] {
    mujoco_box_box = mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX];
    mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = box_box_without_false_depths;
  });
}

Eigen::Isometry3d body_pose(const mjData* d, int body) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const mjtNum* q = d->xquat + 4 * body;
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  return T;
}

// mj_loadXML reads from a path, so the generated MJCF goes through a private temporary file.
Status load_model(const std::string& xml, mjModel** model) {
  char path[] = "/tmp/pushflow_world_XXXXXX.xml";
  const int fd = mkstemps(path, 4);
  PF_CHECK(fd >= 0) << "cannot create a temporary file for the world model";
  const ssize_t written = write(fd, xml.data(), xml.size());
  close(fd);
  if (written != static_cast<ssize_t>(xml.size())) {
    unlink(path);
    return StatusBuilder() << "cannot write the world model to '" << path << "'";
  }
  char error[1024] = "";
  *model = mj_loadXML(path, nullptr, error, sizeof(error));
  unlink(path);
  PF_CHECK(*model != nullptr) << "MuJoCo rejected the generated world model: " << error;
  return Status::Ok();
}

}  // namespace

const char* to_string(EpisodePhase phase) {
  switch (phase) {
    case EpisodePhase::kNotStarted: return "not started";
    case EpisodePhase::kRunning: return "running";
    case EpisodePhase::kSuccess: return "success";
    case EpisodePhase::kStopped: return "stopped";
    case EpisodePhase::kContactLost: return "contact lost";
    case EpisodePhase::kTimeout: return "timeout";
  }
  return "?";
}

namespace {

// MuJoCo reports a texture it cannot decode by a line of the XML it was given; this names the file and why.
Status check_texture_png(const std::string& path, const std::string& assets_dir) {
  const std::string whose =
      assets_dir.empty() ? "the shared assets' box texture" : "box_texture.png of parameter assets_dir";
  std::error_code no_status;
  PF_CHECK(!std::filesystem::is_directory(path, no_status)) << path << ": is a folder, not a PNG image (" << whose
                                                            << ")";
  std::ifstream in(path, std::ios::binary);
  PF_CHECK(in.good()) << path << ": not found or unreadable (" << whose << ")";
  constexpr char kPngSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  char signature[sizeof kPngSignature] = {};
  in.read(signature, sizeof signature);
  PF_CHECK(in.gcount() == sizeof signature && std::memcmp(signature, kPngSignature, sizeof signature) == 0 &&
           !cv::imread(path, cv::IMREAD_UNCHANGED).empty())
      << path << ": not a readable PNG image (" << whose << ")";
  return Status::Ok();
}

}  // namespace

Status PushWorld::create(const PushWorldConfig& config, std::unique_ptr<PushWorld>* world) {
  install_box_box_guard();
  std::string texture_path, model_path;
  PF_RETURN_IF_ERROR(config.find_asset("box_texture.png", &texture_path));
  PF_RETURN_IF_ERROR(config.find_asset("obj_000001.ply", &model_path));
  PF_RETURN_IF_ERROR(check_texture_png(texture_path, config.assets_dir));
  BoxMesh mesh;
  PF_RETURN_IF_ERROR(read_box_ply(model_path, &mesh));
  // The object model is the one place that says how large the box is.
  PushWorldConfig sized = config;
  sized.box.size_m = mesh.extent_m();
  PF_RETURN_IF_ERROR(sized.validate());

  std::unique_ptr<PushWorld> w(new PushWorld());
  w->config_ = sized;
  PF_RETURN_IF_ERROR(load_model(build_mjcf(sized, mesh, texture_path), &w->model_));
  if (sized.clutter.enabled()) {
    // mj_setConst sizes the model's extent, and with it the renderer's depth planes, from where the bodies are: the
    // clutter, far out, would push the near plane past the bumper and the box. A cluttered world keeps the plain
    // world's extent.
    PushWorldConfig plain = sized;
    plain.clutter = ClutterConfig();
    mjModel* plain_model = nullptr;
    PF_RETURN_IF_ERROR(load_model(build_mjcf(plain, mesh, texture_path), &plain_model));
    mjData* plain_data = mj_makeData(plain_model);
    PF_CHECK(plain_data != nullptr) << "MuJoCo could not allocate the world's data";
    mj_forward(plain_model, plain_data);
    mj_setConst(plain_model, plain_data);
    w->plain_extent_ = plain_model->stat.extent;
    mj_deleteData(plain_data);
    mj_deleteModel(plain_model);
  }
  w->data_ = mj_makeData(w->model_);
  PF_CHECK(w->data_ != nullptr) << "MuJoCo could not allocate the world's data";

  const mjModel* m = w->model_;
  auto id = [m](mjtObj type, const char* name) { return mj_name2id(m, type, name); };
  w->robot_body_ = id(mjOBJ_BODY, mjcf_names::kRobotBody);
  w->box_body_ = id(mjOBJ_BODY, mjcf_names::kBoxBody);
  w->floor_geom_ = id(mjOBJ_GEOM, mjcf_names::kFloor);
  w->box_visual_geom_ = id(mjOBJ_GEOM, mjcf_names::kBoxVisual);
  w->camera_id_ = id(mjOBJ_CAMERA, mjcf_names::kCamera);
  w->robot_qpos_ = m->jnt_qposadr[id(mjOBJ_JOINT, mjcf_names::kRobotX)];
  w->robot_qvel_ = m->jnt_dofadr[id(mjOBJ_JOINT, mjcf_names::kRobotX)];
  w->box_qpos_ = m->jnt_qposadr[id(mjOBJ_JOINT, mjcf_names::kBoxJoint)];
  w->box_qvel_ = m->jnt_dofadr[id(mjOBJ_JOINT, mjcf_names::kBoxJoint)];
  w->act_x_ = id(mjOBJ_ACTUATOR, mjcf_names::kDriveX);
  w->act_y_ = id(mjOBJ_ACTUATOR, mjcf_names::kDriveY);
  w->act_yaw_ = id(mjOBJ_ACTUATOR, mjcf_names::kDriveYaw);
  // The generated model always has these; a miss is a bug in the MJCF builder.
  PUSHFLOW_DEMAND(w->robot_body_ >= 0 && w->box_body_ >= 0 && w->floor_geom_ >= 0 && w->box_visual_geom_ >= 0);
  PUSHFLOW_DEMAND(w->camera_id_ >= 0 && w->act_x_ >= 0 && w->act_y_ >= 0 && w->act_yaw_ >= 0);
  const ClutterConfig& k = sized.clutter;
  const std::pair<ClutterKind, int> kinds[] = {{ClutterKind::kBox, k.boxes},
                                               {ClutterKind::kLookalike, k.lookalikes},
                                               {ClutterKind::kCylinder, k.cylinders},
                                               {ClutterKind::kWall, k.walls},
                                               {ClutterKind::kOccluder, k.occluders}};
  for (const auto& [kind, count] : kinds) {
    for (int i = 0; i < count; ++i) {
      const int body = id(mjOBJ_BODY, mjcf_names::clutter_body(kind, i).c_str());
      PUSHFLOW_DEMAND(body >= 0 && m->body_mocapid[body] >= 0 && m->body_geomnum[body] == 1);
      w->clutter_.push_back({static_cast<int>(kind), m->body_mocapid[body], m->body_geomadr[body]});
    }
  }
  mj_forward(w->model_, w->data_);
  *world = std::move(w);
  return Status::Ok();
}

PushWorld::~PushWorld() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void PushWorld::reset(uint64_t seed) { reset(seed, config_.episode.goal_xy_m); }

void PushWorld::reset(uint64_t seed, const Eigen::Vector2d& goal_xy_m) { reset(draw_trial(seed, goal_xy_m)); }

TrialParameters PushWorld::draw_trial(uint64_t seed, const Eigen::Vector2d& goal_xy_m) const {
  const RandomizationConfig& z = config_.randomization;
  SeededRandom random(seed);
  TrialParameters t;
  t.seed = seed;
  t.goal_xy_m = goal_xy_m;
  // Fixed draw order: changing it changes what every seed means.
  t.ground_friction = random.uniform(z.ground_friction_min, z.ground_friction_max);
  t.box_mass_kg = random.uniform(z.box_mass_min_kg, z.box_mass_max_kg);
  t.box_com_offset_m.x() = random.uniform(-z.box_com_offset_max_m.x(), z.box_com_offset_max_m.x());
  t.box_com_offset_m.y() = random.uniform(-z.box_com_offset_max_m.y(), z.box_com_offset_max_m.y());
  t.robot_yaw_rad = random.uniform(-z.robot_yaw_max_rad, z.robot_yaw_max_rad);
  t.box_yaw_offset_rad = random.uniform(-z.box_yaw_max_rad, z.box_yaw_max_rad);
  const double half_face = pushed_face_width_m(config_.box, config_.episode.pushed_face) / 2;
  t.lateral_offset_m = random.uniform(-1.0, 1.0) * z.lateral_offset_max_ratio * half_face;
  if (z.start_gap_max_m > 0) t.start_gap_m = random.uniform(0.0, z.start_gap_max_m);  // last: earlier draws stay
  return t;
}

void PushWorld::reset(const TrialParameters& trial) {
  trial_ = trial;
  apply_trial_physics();
  place_for_trial();
  place_clutter();
  command_v_ = command_w_ = 0;
  setpoint_v_ = setpoint_w_ = 0;
  command_time_ns_ = time_ns();
  last_contact_ns_ = time_ns();
  last_moving_ns_ = -1;
  push_ended_ns_ = -1;
  episode_ = EpisodeStatus();
  episode_.phase = EpisodePhase::kRunning;
  episode_.start_ns = time_ns();
}

void PushWorld::apply_trial_physics() {
  mjModel* m = model_;
  m->geom_friction[3 * floor_geom_] = trial_.ground_friction;
  const Eigen::Vector3d s = config_.box.size_m;
  const double mass = trial_.box_mass_kg;
  m->body_mass[box_body_] = mass;
  // A uniform box's inertia about its centre; the COM offset is small, so this stays a good approximation.
  m->body_inertia[3 * box_body_ + 0] = mass * (s.y() * s.y() + s.z() * s.z()) / 12;
  m->body_inertia[3 * box_body_ + 1] = mass * (s.x() * s.x() + s.z() * s.z()) / 12;
  m->body_inertia[3 * box_body_ + 2] = mass * (s.x() * s.x() + s.y() * s.y()) / 12;
  for (int k = 0; k < 3; ++k) m->body_ipos[3 * box_body_ + k] = trial_.box_com_offset_m[k];
  mj_setConst(m, data_);
  if (!clutter_.empty()) m->stat.extent = plain_extent_;
}

void PushWorld::place_for_trial() {
  PlanarPlacement p = place_in_contact(config_, trial_.robot_yaw_rad, trial_.box_yaw_offset_rad,
                                       trial_.lateral_offset_m, kStartGapM);
  // A start gap backs the robot off along its own heading, so the box stays ahead of its camera.
  p.robot_xy -= trial_.start_gap_m * Eigen::Vector2d(std::cos(p.robot_yaw), std::sin(p.robot_yaw));
  mj_resetData(model_, data_);
  RobotPlanarState robot;
  robot.x = p.robot_xy.x();
  robot.y = p.robot_xy.y();
  robot.theta = p.robot_yaw;
  ObjectPlanarState object;
  object.x = p.box_xy.x();
  object.y = p.box_xy.y();
  object.theta = p.box_yaw;
  teleport(robot, object);
}

void PushWorld::teleport(const RobotPlanarState& robot, const ObjectPlanarState& object) {
  // The box upright on the floor; its quaternion written as it always was, so trials stay bit for bit the same.
  const Eigen::Quaterniond yaw(std::cos(object.theta / 2), 0, 0, std::sin(object.theta / 2));
  place(robot, Eigen::Vector3d(object.x, object.y, config_.box.size_m.z() / 2), yaw);
}

void PushWorld::teleport(const RobotPlanarState& robot, const Eigen::Isometry3d& T_W_O) {
  place(robot, T_W_O.translation(), Eigen::Quaterniond(T_W_O.linear()));
}

void PushWorld::place(const RobotPlanarState& robot, const Eigen::Vector3d& box_position,
                      const Eigen::Quaterniond& box_rotation) {
  mjtNum* q = data_->qpos;
  q[robot_qpos_ + 0] = robot.x;
  q[robot_qpos_ + 1] = robot.y;
  q[robot_qpos_ + 2] = robot.theta;
  for (int i = 0; i < 3; ++i) q[box_qpos_ + i] = box_position[i];
  q[box_qpos_ + 3] = box_rotation.w();
  q[box_qpos_ + 4] = box_rotation.x();
  q[box_qpos_ + 5] = box_rotation.y();
  q[box_qpos_ + 6] = box_rotation.z();
  for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = 0;
  for (int i = 0; i < model_->nv; ++i) data_->qacc_warmstart[i] = 0;
  setpoint_v_ = setpoint_w_ = 0;
  data_->time = static_cast<double>(step_count_) / config_.physics_hz;
  mj_forward(model_, data_);
}

CommandResult PushWorld::set_command(double v_mps, double w_radps) {
  if (!std::isfinite(v_mps) || !std::isfinite(w_radps)) return CommandResult::kRejected;
  const RobotConfig& r = config_.robot;
  const double v = std::clamp(v_mps, -r.v_max_mps, r.v_max_mps);
  const double w = std::clamp(w_radps, -r.w_max_radps, r.w_max_radps);
  command_v_ = v;
  command_w_ = w;
  command_time_ns_ = time_ns();
  return (v != v_mps || w != w_radps) ? CommandResult::kClamped : CommandResult::kAccepted;
}

void PushWorld::end_push() {
  set_command(0.0, 0.0);
  if (push_ended_ns_ < 0) push_ended_ns_ = time_ns();
}

void PushWorld::update_setpoint(double dt_s) {
  const RobotConfig& r = config_.robot;
  const bool stale = static_cast<double>(time_ns() - command_time_ns_) * 1e-9 > r.cmd_timeout_s;
  const double target_v = stale ? 0.0 : command_v_, target_w = stale ? 0.0 : command_w_;
  const double dv = r.a_max_mps2 * dt_s, dw = r.alpha_max_radps2 * dt_s;
  setpoint_v_ += std::clamp(target_v - setpoint_v_, -dv, dv);
  setpoint_w_ += std::clamp(target_w - setpoint_w_, -dw, dw);
}

void PushWorld::write_actuator_controls() {
  // The slides are world-fixed: servo the world velocity of a differential drive, whose lateral speed is zero.
  const double theta = data_->qpos[robot_qpos_ + 2];
  // The servo is a first-order lag (tau); while the heading turns at w, the target velocity rotates, and a lagging
  // servo would slide the base sideways by w tau rad. Leading the target by (1 + i w tau) cancels that.
  const double lead = setpoint_w_ * config_.robot.velocity_time_constant_s;
  data_->ctrl[act_x_] = setpoint_v_ * (std::cos(theta) - lead * std::sin(theta));
  data_->ctrl[act_y_] = setpoint_v_ * (std::sin(theta) + lead * std::cos(theta));
  data_->ctrl[act_yaw_] = setpoint_w_;
}

void PushWorld::step() {
  const double dt_s = 1.0 / config_.physics_hz;
  update_setpoint(dt_s);
  write_actuator_controls();
  mj_step(model_, data_);
  move_occluders();
  // mj_step leaves body and camera poses at the state before its integration; bring them to the new state so that
  // poses, renders and planar states all describe the same instant.
  mj_kinematics(model_, data_);
  mj_camlight(model_, data_);
  ++step_count_;
  update_episode();
}

void PushWorld::advance_to(int64_t t_ns) {
  const int64_t target_steps = std::llround(static_cast<double>(t_ns) * 1e-9 * config_.physics_hz);
  while (step_count_ < target_steps) step();
}

void PushWorld::advance_by(double dt_s) {
  const int64_t steps = std::llround(dt_s * config_.physics_hz);
  for (int64_t i = 0; i < steps; ++i) step();
}

int64_t PushWorld::time_ns() const {
  return std::llround(static_cast<double>(step_count_) * 1e9 / config_.physics_hz);
}

void PushWorld::update_episode() {
  if (episode_.phase != EpisodePhase::kRunning) return;
  const int64_t now = time_ns();
  const EpisodeConfig& e = config_.episode;
  if (in_contact()) last_contact_ns_ = now;
  if (setpoint_v_ != 0 || setpoint_w_ != 0) last_moving_ns_ = now;
  const ObjectPlanarState o = object_state();
  const double goal_distance = (Eigen::Vector2d(o.x, o.y) - trial_.goal_xy_m).norm();
  const bool at_rest = setpoint_v_ == 0 && setpoint_w_ == 0;
  const bool ended_by_controller = push_ended_ns_ >= 0 && at_rest;
  const bool arrived = goal_distance <= e.arrival_radius_m;
  const bool settled = e.settle_s > 0 && last_moving_ns_ >= 0 &&
                       static_cast<double>(now - last_moving_ns_) * 1e-9 >= e.settle_s;
  char detail[160];
  if (ended_by_controller || arrived || settled) {
    episode_.phase = goal_distance <= e.success_radius_m ? EpisodePhase::kSuccess : EpisodePhase::kStopped;
    const char* why = ended_by_controller ? "the controller ended the push" : arrived ? "box arrived" : "robot stopped";
    std::snprintf(detail, sizeof(detail), "%s; box %.3f m from the goal (success radius %.3f m)", why, goal_distance,
                  e.success_radius_m);
  } else if (static_cast<double>(now - last_contact_ns_) * 1e-9 > e.contact_lost_s) {
    episode_.phase = EpisodePhase::kContactLost;
    std::snprintf(detail, sizeof(detail), "no robot-box contact for %.2f s; box %.3f m from the goal",
                  e.contact_lost_s, goal_distance);
  } else if (static_cast<double>(now - episode_.start_ns) * 1e-9 >= e.timeout_s) {
    episode_.phase = EpisodePhase::kTimeout;
    std::snprintf(detail, sizeof(detail), "%.1f s elapsed; box %.3f m from the goal", e.timeout_s, goal_distance);
  } else {
    return;
  }
  episode_.end_ns = now;
  episode_.push_end_ns = ended_by_controller ? push_ended_ns_ : settled && !arrived ? last_moving_ns_ : now;
  episode_.detail = detail;
}

double PushWorld::robot_box_gap_m() const {
  const RobotPlanarState r = robot_state();
  const ObjectPlanarState o = object_state();
  const OrientedRectangle robot{{r.x, r.y}, r.theta, {config_.robot.length_m / 2, config_.robot.width_m / 2}};
  const OrientedRectangle box{{o.x, o.y}, o.theta, config_.box.size_m.head<2>() / 2};
  return rectangle_distance(robot, box);
}

BumperLoad PushWorld::bumper_load() const {
  BumperLoad load;
  const Eigen::Isometry3d T_R_W = T_W_R().inverse();
  double moment = 0;  // sum of force * y_R
  for (int i = 0; i < data_->ncon; ++i) {
    const int body1 = model_->geom_bodyid[data_->contact[i].geom1];
    const int body2 = model_->geom_bodyid[data_->contact[i].geom2];
    if (!((body1 == robot_body_ && body2 == box_body_) || (body1 == box_body_ && body2 == robot_body_))) continue;
    mjtNum force[6];  // in the contact frame, the normal first
    mj_contactForce(model_, data_, i, force);
    const double normal = std::abs(force[0]);
    const Eigen::Vector3d at_W(data_->contact[i].pos[0], data_->contact[i].pos[1], data_->contact[i].pos[2]);
    load.force_n += normal;
    moment += normal * (T_R_W * at_W).y();
  }
  if (load.force_n > 0) load.lateral_m = moment / load.force_n;
  return load;
}

RobotPlanarState PushWorld::robot_state() const {
  RobotPlanarState s;
  const mjtNum* q = data_->qpos + robot_qpos_;
  const mjtNum* qd = data_->qvel + robot_qvel_;
  s.x = q[0];
  s.y = q[1];
  s.theta = wrap_angle(q[2]);
  s.v = qd[0] * std::cos(q[2]) + qd[1] * std::sin(q[2]);
  s.w = qd[2];
  return s;
}

ObjectPlanarState PushWorld::object_state() const {
  // Free joint: qpos = position and orientation of the body frame (the box centre); qvel = linear velocity of that
  // point in W, then angular velocity in O.
  const mjtNum* q = data_->qpos + box_qpos_;
  const mjtNum* qd = data_->qvel + box_qvel_;
  const Eigen::Matrix3d R_W_O = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  ObjectPlanarState s;
  s.x = q[0];
  s.y = q[1];
  s.theta = yaw_of(R_W_O);
  s.vx = qd[0];
  s.vy = qd[1];
  s.omega = (R_W_O * Eigen::Vector3d(qd[3], qd[4], qd[5])).z();
  return s;
}

Eigen::Isometry3d PushWorld::T_W_R() const { return body_pose(data_, robot_body_); }
Eigen::Isometry3d PushWorld::T_W_O() const { return body_pose(data_, box_body_); }

Eigen::Isometry3d PushWorld::T_R_C() const { return camera_mount_R_C(config_.camera); }

camera::PinholeCamera PushWorld::intrinsics() const {
  camera::PinholeCamera k;
  k.width = config_.camera.width_px;
  k.height = config_.camera.height_px;
  const Eigen::Vector4d f = config_.camera.intrinsics_px();
  k.fx = f[0];
  k.fy = f[1];
  k.cx = f[2];
  k.cy = f[3];
  return k;
}

namespace {

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

void PushWorld::place_clutter() {
  if (clutter_.empty()) return;
  const ClutterConfig& k = config_.clutter;
  SeededRandom random(mix_seed(trial_.seed, 0xC1077E5u));
  const Eigen::Vector2d a = config_.episode.box_start_xy_m, b = trial_.goal_xy_m;
  const double length = (b - a).norm();
  const Eigen::Vector2d along = length > 1e-9 ? Eigen::Vector2d((b - a) / length) : Eigen::Vector2d::UnitX();
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d robot_start(data_->qpos[robot_qpos_], data_->qpos[robot_qpos_ + 1]);
  const double path_yaw = std::atan2(along.y(), along.x());
  // Walls: ahead, left, right and behind the push, in an order drawn per trial.
  std::array<int, 4> sides = {0, 1, 2, 3};
  const auto pick = [&random](int n) { return static_cast<int>(random.uniform(0, n - 0.001)); };  // 0 .. n-1
  for (int i = 3; i > 0; --i) std::swap(sides[static_cast<size_t>(i)], sides[static_cast<size_t>(pick(i + 1))]);
  int wall = 0;
  occluder_passes_.clear();
  for (const ClutterObject& o : clutter_) {
    mjtNum* size = model_->geom_size + 3 * o.geom;
    double z = 0, yaw = random.uniform(0, 2 * M_PI);
    Eigen::Vector2d xy;
    if (o.kind != static_cast<int>(ClutterKind::kLookalike))
      model_->geom_matid[o.geom] =
          mj_name2id(model_, mjOBJ_MATERIAL, mjcf_names::clutter_material(pick(kClutterLooks)).c_str());
    switch (static_cast<ClutterKind>(o.kind)) {
      case ClutterKind::kWall: {
        const int side = sides[static_cast<size_t>(wall++)];
        const double beyond = k.region_m + random.uniform(0.5, 2.0);
        const bool lengthwise = side == 1 || side == 2;  // left and right walls run along the push
        xy = side == 0   ? Eigen::Vector2d(b + along * beyond)
             : side == 3 ? Eigen::Vector2d(a - along * beyond)
                         : Eigen::Vector2d(a + along * (length / 2) + across * (side == 1 ? beyond : -beyond));
        yaw = path_yaw + (lengthwise ? M_PI / 2 : 0);  // the wall's long axis is its local y
        size[0] = 0.05;
        size[1] = lengthwise ? length / 2 + k.region_m + 1 : k.region_m + 1;
        size[2] = random.uniform(0.8, 1.5);
        z = size[2];
        break;
      }
      case ClutterKind::kOccluder: {
        // A flat thing passing over the box's near half, as a hand or a tool would: nearer the camera than the
        // box, and beyond the renderer's near plane (0.4 m with the model's extent).
        const OccluderPass pass{random.uniform(5, 9), 0, random.uniform(0.4, 1.0), random.uniform(0.56, 0.62),
                                random.uniform(0.45, 0.48)};
        occluder_passes_.push_back(
            {pass.period_s, random.uniform(0, pass.period_s), pass.speed_mps, pass.x_m, pass.z_m});
        size[0] = 0.05;                       // a flat thing, a hand's or a tool's size
        size[1] = random.uniform(0.04, 0.1);  // half its width across the view
        size[2] = 0.02;
        continue;
      }
      default: {
        if (o.kind == static_cast<int>(ClutterKind::kBox)) {
          size[0] = random.uniform(0.1, 0.35);
          size[1] = random.uniform(0.1, 0.35);
          size[2] = random.uniform(0.1, 0.4);
          z = size[2];
        } else if (o.kind == static_cast<int>(ClutterKind::kCylinder)) {
          size[0] = random.uniform(0.08, 0.3);
          size[1] = random.uniform(0.15, 0.6);
          z = size[1];
        } else {
          z = config_.box.size_m.z() / 2;
        }
        // A place off the push's line and away from the robot's start; hidden below the floor when none is found.
        const double footprint = std::hypot(size[0], size[1]);
        bool found = false;
        for (int attempt = 0; attempt < 100 && !found; ++attempt) {
          xy = a + along * random.uniform(-k.region_m, length + k.region_m) +
               across * random.uniform(-k.region_m, k.region_m);
          const double off_line = distance_to_segment(xy, a, b);
          found = off_line > k.corridor_m + footprint && off_line <= k.region_m &&
                  (xy - robot_start).norm() > 1.5 + footprint;
        }
        if (!found) z = -10;
      }
    }
    mjtNum* pos = data_->mocap_pos + 3 * o.mocap;
    pos[0] = xy.x();
    pos[1] = xy.y();
    pos[2] = z;
    mjtNum* quat = data_->mocap_quat + 4 * o.mocap;
    quat[0] = std::cos(yaw / 2);
    quat[1] = quat[2] = 0;
    quat[3] = std::sin(yaw / 2);
  }
  move_occluders();
  mj_kinematics(model_, data_);
}

void PushWorld::move_occluders() {
  if (occluder_passes_.empty()) return;
  const Eigen::Isometry3d robot = T_W_R();
  const double t = static_cast<double>(time_ns() - episode_.start_ns) * 1e-9;
  size_t pass = 0;
  for (const ClutterObject& o : clutter_) {
    if (o.kind != static_cast<int>(ClutterKind::kOccluder)) continue;
    const OccluderPass& p = occluder_passes_[pass++];
    // Across the view (y_R from -0.8 to 0.8 m, one way then the other), then out of it until the next period.
    const double u = std::fmod(t + p.phase_s, p.period_s), crossing_s = 1.6 / p.speed_mps;
    const bool back = static_cast<int64_t>(std::floor((t + p.phase_s) / p.period_s)) % 2 == 1;
    const double y = u < crossing_s ? (back ? 0.8 - p.speed_mps * u : -0.8 + p.speed_mps * u) : 5.0;
    const Eigen::Vector3d p_W = robot * Eigen::Vector3d(p.x_m, y, u < crossing_s ? p.z_m : -5.0);
    const Eigen::Quaterniond q(robot.linear());
    mjtNum* pos = data_->mocap_pos + 3 * o.mocap;
    mjtNum* quat = data_->mocap_quat + 4 * o.mocap;
    for (int i = 0; i < 3; ++i) pos[i] = p_W[i];
    quat[0] = q.w();
    quat[1] = q.x();
    quat[2] = q.y();
    quat[3] = q.z();
  }
}

}  // namespace pushflow::sim
