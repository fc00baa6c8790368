// pushflow-collect-pushes: runs randomized pushes in the simulated world, headless, and writes a step log
// (the CSV the trainer reads). Each episode is a fresh trial (box yaw, contact offset, friction, mass, centre of
// mass drawn by the world) driven by an exploratory or a goal-directed policy.

#include "push_policies.h"

#include <pushflow/pnn/step_log.h>
#include <pushflow/sim/push_world.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

namespace {

constexpr const char* kUsage = R"(usage: pushflow-collect-pushes --out FILE.csv [options]

Runs randomized in-contact pushes in the simulated world (no rendering) and writes one step-log row per control step:
  episode,t_s,rx,ry,rtheta,rv,rw,ox,oy,otheta,ovx,ovy,oomega,u_v,u_w

options:
  --out FILE            step log to write (required)
  --episodes N          number of trials (default 200)
  --seed S              first trial seed; trial i uses S + i (default 1)
  --dt S                control step in seconds (default 0.1)
  --max-steps N         steps per trial at most (default 250)
  --goal-fraction F     fraction of trials driven towards a goal, the rest explore (default 0.4)
  --after-loss N        steps still logged after the world reports the contact lost (default 10)
  -h, --help            this text
)";

struct Options {
  std::string out;
  int episodes = 200;
  uint64_t seed = 1;
  double dt_s = 0.1;
  int max_steps = 250;
  double goal_fraction = 0.4;
  int after_loss = 10;
};

bool parse_args(int argc, char** argv, Options* o, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        *error = std::string(name) + " needs a value";
        return nullptr;
      }
      return argv[++i];
    };
    const char* v = nullptr;
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "--out") {
      if (!(v = value("--out"))) return false;
      o->out = v;
    } else if (a == "--episodes") {
      if (!(v = value("--episodes"))) return false;
      o->episodes = std::atoi(v);
    } else if (a == "--seed") {
      if (!(v = value("--seed"))) return false;
      o->seed = std::strtoull(v, nullptr, 10);
    } else if (a == "--dt") {
      if (!(v = value("--dt"))) return false;
      o->dt_s = std::atof(v);
    } else if (a == "--max-steps") {
      if (!(v = value("--max-steps"))) return false;
      o->max_steps = std::atoi(v);
    } else if (a == "--goal-fraction") {
      if (!(v = value("--goal-fraction"))) return false;
      o->goal_fraction = std::atof(v);
    } else if (a == "--after-loss") {
      if (!(v = value("--after-loss"))) return false;
      o->after_loss = std::atoi(v);
    } else {
      *error = "unknown argument '" + a + "'";
      return false;
    }
  }
  if (o->out.empty()) *error = "--out is required";
  else if (o->episodes < 1) *error = "--episodes must be >= 1";
  else if (!(o->dt_s > 0)) *error = "--dt must be positive";
  else if (o->max_steps < 2) *error = "--max-steps must be >= 2";
  else if (!(o->goal_fraction >= 0 && o->goal_fraction <= 1)) *error = "--goal-fraction must be in [0, 1]";
  return error->empty();
}

Eigen::Matrix<float, 11, 1> state_of(const pushflow::sim::PushWorld& world) {
  const auto r = world.robot_state();
  const auto o = world.object_state();
  Eigen::Matrix<float, 11, 1> s;
  s << r.x, r.y, r.theta, r.v, r.w, o.x, o.y, o.theta, o.vx, o.vy, o.omega;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushflow;
  Options options;
  std::string error;
  if (!parse_args(argc, argv, &options, &error)) {
    std::cerr << "pushflow-collect-pushes: " << error << "\n\n" << kUsage;
    return 2;
  }
  sim::PushWorldConfig config;
  config.episode.timeout_s = options.max_steps * options.dt_s + 1.0;  // the step limit ends trials, not the world
  config.episode.arrival_radius_m = config.episode.success_radius_m;  // a trial ends when the box comes near the goal
  std::unique_ptr<sim::PushWorld> world;
  Status s = sim::PushWorld::create(config, &world);
  if (!s.ok()) {
    std::cerr << "pushflow-collect-pushes: " << s.message() << "\n";
    return 1;
  }
  pnn::StepLogWriter log;
  s = log.open(options.out);
  if (!s.ok()) {
    std::cerr << "pushflow-collect-pushes: " << s.message() << "\n";
    return 1;
  }
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), goal_angle(-0.8, 0.8), goal_range(2.0, 6.0);
  long long rows = 0;
  int lost = 0;
  for (int e = 0; e < options.episodes; ++e) {
    const uint64_t trial_seed = options.seed + static_cast<uint64_t>(e);
    const double angle = goal_angle(rng), range = goal_range(rng);
    const Eigen::Vector2d goal(range * std::cos(angle), range * std::sin(angle));
    world->reset(trial_seed, goal);
    const bool goal_directed = unit(rng) < options.goal_fraction;
    train_pnn::PushPolicy policy(goal_directed ? train_pnn::PolicyKind::kGoalDirected
                                               : train_pnn::PolicyKind::kExploratory,
                                 goal, trial_seed * 7919 + 13);
    const double t0_ns = static_cast<double>(world->time_ns());
    int steps_after_end = -1;
    for (int step = 0; step < options.max_steps; ++step) {
      const auto r = world->robot_state();
      const auto o = world->object_state();
      const Eigen::Vector2d u = policy.command(r, o, options.dt_s);
      world->set_command(u.x(), u.y());
      log.write(std::to_string(trial_seed), (static_cast<double>(world->time_ns()) - t0_ns) * 1e-9, state_of(*world),
                static_cast<float>(u.x()), static_cast<float>(u.y()));
      ++rows;
      world->advance_by(options.dt_s);
      if (world->episode().ended() && steps_after_end < 0) {
        steps_after_end = 0;
        if (world->episode().phase == sim::EpisodePhase::kContactLost) ++lost;
      }
      if (steps_after_end >= 0 && ++steps_after_end > options.after_loss) break;
    }
    if ((e + 1) % 20 == 0 || e + 1 == options.episodes) {
      std::printf("episode %d/%d  rows %lld  contact lost in %d\n", e + 1, options.episodes, rows, lost);
      std::fflush(stdout);
    }
  }
  s = log.close();
  if (!s.ok()) {
    std::cerr << "pushflow-collect-pushes: " << s.message() << "\n";
    return 1;
  }
  std::printf("wrote %lld rows of %d episodes to %s\n", rows, options.episodes, options.out.c_str());
  return 0;
}
