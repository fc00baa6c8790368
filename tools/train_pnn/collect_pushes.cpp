// pushflow-collect-pushes: runs randomized pushes in the simulated world, headless, and writes a step log
// (the CSV the trainer reads). Each episode is a fresh trial (box yaw, contact offset, friction, mass, centre of
// mass drawn by the world) driven by an exploratory or a goal-directed policy.

#include "push_policies.h"

#include <pnn/step_log.h>
#include <sim/push_world.h>

#include <tool_cli.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

namespace {

constexpr const char* kUsage = R"(usage: pushflow-collect-pushes --out FILE.csv [options]

Runs randomized in-contact pushes in the simulated world (no rendering) and writes one step-log row per control step:
  episode,t_s,rx,ry,rtheta,rv,rw,ox,oy,otheta,ovx,ovy,oomega,u_v,u_w)";

struct Options {
  std::string out;
  int episodes = 200;
  uint64_t seed = 1;
  double dt_s = 0.1;
  int max_steps = 250;
  double goal_fraction = 0.4;
  int after_loss = 10;
};

// Parses the command line into o; returns -1 to go on, else the exit code (0 after --help, 1 on bad input).
int parse_args(int argc, char** argv, Options* o) {
  namespace cli = pushflow::tool_cli;
  CLI::App app{"", "pushflow-collect-pushes"};
  cli::configure(&app, kUsage);
  app.add_option("--out", o->out, "step log to write (required)")->option_text("FILE")->required();
  app.add_option("--episodes", o->episodes, "number of trials (default 200)")
      ->option_text("N")
      ->transform(cli::Integer(1, 100000000));
  app.add_option("--seed", o->seed, "first trial seed; trial i uses S + i (default 1)")
      ->option_text("S")
      ->transform(cli::Integer<uint64_t>(0, std::numeric_limits<uint64_t>::max()));
  app.add_option("--dt", o->dt_s, "control step in seconds (default 0.1)")
      ->option_text("S")
      ->transform(cli::Number(0.0, 10.0, true));
  app.add_option("--max-steps", o->max_steps, "steps per trial at most (default 250)")
      ->option_text("N")
      ->transform(cli::Integer(2, 100000000));
  app.add_option("--goal-fraction", o->goal_fraction,
                 "fraction of trials driven towards a goal, the rest explore (default 0.4)")
      ->option_text("F")
      ->transform(cli::Number(0.0, 1.0));
  app.add_option("--after-loss", o->after_loss,
                 "steps still logged after the world reports the contact lost (default 10)")
      ->option_text("N")
      ->transform(cli::Integer(0, 100000000));
  return cli::parse(&app, "pushflow-collect-pushes", argc, argv);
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
  if (const int rc = parse_args(argc, argv, &options); rc >= 0) return rc;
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
