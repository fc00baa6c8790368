// pushflow-evaluate-mppi: closed-loop pushing trials in the simulated world with the MPPI controller fed by the
// ground-truth state (the "MoCap" baseline), to measure what a trained model is worth to the controller.
// Success as in the thesis: the push ends (the controller stops the robot, or the box arrives) with the box within
// the world's success radius (1 m) of the goal, contact kept, within the time limit (30 s).

#include <mppi/mppi.h>
#include <pushflow/pnn/model_file.h>
#include <pushflow/sim/push_world.h>
#include <mppi/push_rollout.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <string>

namespace {

constexpr const char* kUsage = R"(usage: pushflow-evaluate-mppi --model MODEL.pnn [options]

Runs pushing trials in the simulated world: MPPI (thesis parameters) on the ground-truth state, 10 Hz.
Prints one line per trial and the success rate, mean final distance and mean time.

options:
  --model FILE          dynamics model (required)
  --trials N            trials per goal (default 10)
  --seed S              first trial seed (default 5000)
  --goal X,Y            a goal; may be repeated (default: 5,0 and 4,2)
  --samples N           MPPI samples (default 150)
  --temperature X       MPPI lambda (default 0.3)
  --propagation P       mean, ts1 or tsinf (default mean)
  --cost-goal X, --cost-terminal X, --cost-control X, --cost-contact X, --cost-alignment X,
  --cost-disagreement X
                        MPPI cost weights (defaults as the mppi plugin's)
  --goal-tolerance M    the controller stops with the box this near the goal (default 0.1)
  --give-up-radius M    ... or this near when its plan brings the box no closer (default 0.5)
  --min-progress M      ... closer by at least this much (default 0.02)
  --lateral-tolerance M free sideways drift of the box on the bumper (default 0.1)
  --smoothing N         odd moving-average window over the plan (default 1: off)
  --sigma-v X, --sigma-w X   sampling noise (defaults 0.15 m/s, 0.3 rad/s)
  --success-radius M    a finished push within this distance is a success (default 1.0)
  --trace FILE          write every control step as CSV (trial, t, robot x y theta, box x y theta, v, w)
  -h, --help            this text
)";

// A whole-string number, or false.
bool parse_number(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(*value);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushflow;
  std::string model_path;
  double trials = 10, samples = 150, seed = 5000, smoothing = 1, temperature = 0.3;
  std::string propagation = "mean";
  mppi::PushTask task;
  sim::PushWorldConfig world_config;
  std::string trace_path;
  Eigen::Vector2f sigma = mppi::MppiOptions().noise_sigma;
  std::vector<Eigen::Vector2d> goals;
  const std::map<std::string, double*> double_options = {
      {"--trials", &trials}, {"--samples", &samples}, {"--seed", &seed}, {"--smoothing", &smoothing},
      {"--temperature", &temperature}, {"--success-radius", &world_config.episode.success_radius_m}};
  const std::map<std::string, float*> float_options = {
      {"--cost-goal", &task.weights.goal},
      {"--cost-terminal", &task.weights.terminal_goal},
      {"--cost-control", &task.weights.control},
      {"--cost-contact", &task.weights.contact},
      {"--cost-alignment", &task.weights.alignment},
      {"--cost-disagreement", &task.weights.disagreement},
      {"--lateral-tolerance", &task.lateral_tolerance_m},
      {"--goal-tolerance", &task.stop.goal_tolerance_m},
      {"--give-up-radius", &task.stop.give_up_radius_m},
      {"--min-progress", &task.stop.min_progress_m},
      {"--sigma-v", &sigma.x()},
      {"--sigma-w", &sigma.y()}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "pushflow-evaluate-mppi: " << a << " needs a value (or is unknown)\n\n" << kUsage;
      return 2;
    }
    const std::string v = argv[++i];
    const auto as_double = double_options.find(a);
    const auto as_float = float_options.find(a);
    if (as_double != double_options.end() || as_float != float_options.end()) {
      double x = 0;
      if (!parse_number(v, &x)) {
        std::cerr << "pushflow-evaluate-mppi: " << a << " needs a number, got '" << v << "'\n";
        return 2;
      }
      if (as_double != double_options.end()) *as_double->second = x;
      else *as_float->second = static_cast<float>(x);
    } else if (a == "--model") {
      model_path = v;
    } else if (a == "--propagation") {
      propagation = v;
    } else if (a == "--trace") {
      trace_path = v;
    } else if (a == "--goal") {
      double x = 0, y = 0;
      if (std::sscanf(v.c_str(), "%lf,%lf", &x, &y) != 2) {
        std::cerr << "pushflow-evaluate-mppi: --goal needs X,Y\n";
        return 2;
      }
      goals.emplace_back(x, y);
    } else {
      std::cerr << "pushflow-evaluate-mppi: unknown option '" << a << "'\n\n" << kUsage;
      return 2;
    }
  }
  if (model_path.empty() || trials < 1 || trials > 1e6 || seed < 0 || seed > 1e18 || samples > 1e6 ||
      std::abs(smoothing) > 999) {
    std::cerr << "pushflow-evaluate-mppi: --model is required; --trials must be in [1, 1e6], --seed in [0, 1e18], "
                 "--samples at most 1e6, --smoothing at most 999\n\n"
              << kUsage;
    return 2;
  }
  const int trials_per_goal = static_cast<int>(trials);
  const uint64_t first_seed = static_cast<uint64_t>(seed);
  mppi::MppiOptions options;
  options.num_samples = static_cast<int>(samples);
  options.temperature = temperature;
  options.smoothing_window = static_cast<int>(smoothing);
  options.noise_sigma = sigma;
  Status valid = options.validate();
  if (!valid.ok()) {
    std::cerr << "pushflow-evaluate-mppi: " << valid.message() << "\n";
    return 2;
  }
  if (goals.empty()) goals = {{5.0, 0.0}, {4.0, 2.0}};
  pnn::Propagation mode;
  if (!pnn::parse_propagation(propagation, &mode)) {
    std::cerr << "pushflow-evaluate-mppi: --propagation must be mean, ts1 or tsinf\n";
    return 2;
  }
  pnn::Ensemble model;
  Status s = pnn::load_model(model_path, &model);
  if (!s.ok()) {
    std::cerr << "pushflow-evaluate-mppi: " << s.message() << "\n";
    return 1;
  }
  std::unique_ptr<sim::PushWorld> world;
  s = sim::PushWorld::create(world_config, &world);
  if (!s.ok()) {
    std::cerr << "pushflow-evaluate-mppi: " << s.message() << "\n";
    return 1;
  }
  std::FILE* trace = nullptr;
  if (!trace_path.empty()) {
    trace = std::fopen(trace_path.c_str(), "w");
    if (trace == nullptr) {
      std::cerr << "pushflow-evaluate-mppi: cannot write --trace file '" << trace_path << "'\n";
      return 1;
    }
    std::fprintf(trace, "trial,t_s,robot_x,robot_y,robot_theta,box_x,box_y,box_theta,v,w\n");
  }
  const double dt_s = 0.1;
  int successes = 0, count = 0;
  double distance_sum = 0, time_sum = 0;
  for (const Eigen::Vector2d& goal : goals) {
    int goal_successes = 0;
    double goal_distance_sum = 0, goal_distance_sq = 0;
    for (int t = 0; t < trials_per_goal; ++t, ++count) {
      const uint64_t trial_seed = first_seed + static_cast<uint64_t>(count);
      world->reset(trial_seed, goal);
      options.seed = trial_seed;
      mppi::Mppi controller(options);
      mppi::PushRolloutEvaluator evaluator(&model, mode, trial_seed + 1);
      task.goal_xy_m = goal.cast<float>();
      bool contact_latched = false, finished = false;
      pnn::StateBatch planned;
      while (!world->episode().ended()) {
        const auto r = world->robot_state();
        const auto o = world->object_state();
        mppi::PushState state;
        state << r.x, r.y, r.theta, r.v, r.w, o.x, o.y, o.theta, o.vx, o.vy, o.omega;
        if (!contact_latched) {  // as the mppi node does
          task.contact_offset_m = mppi::contact_offset_from_state(state);
          evaluator.set_task(task);
          contact_latched = true;
        }
        evaluator.set_state(state);
        if (finished) {  // the final control action was sent: the world judges once the robot is at rest
          world->advance_by(dt_s);
          continue;
        }
        controller.optimize(evaluator);
        evaluator.rollout_mean(controller.nominal(), &planned);
        finished = mppi::push_finished(task, planned);
        const Eigen::Vector2f u = finished ? Eigen::Vector2f::Zero() : controller.first_control();
        if (trace != nullptr) {
          std::fprintf(trace, "%d,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f\n", count,
                       static_cast<double>(world->time_ns() - world->episode().start_ns) * 1e-9, r.x, r.y, r.theta,
                       o.x, o.y, o.theta, u.x(), u.y());
        }
        if (finished) world->end_push();
        else world->set_command(u.x(), u.y());
        controller.shift();
        world->advance_by(dt_s);
      }
      const auto o = world->object_state();
      const double distance = std::hypot(o.x - goal.x(), o.y - goal.y());
      const double duration = static_cast<double>(world->episode().push_end_ns - world->episode().start_ns) * 1e-9;
      const bool success = world->episode().phase == sim::EpisodePhase::kSuccess;
      successes += success;
      distance_sum += distance;
      goal_successes += success;
      goal_distance_sum += distance;
      goal_distance_sq += distance * distance;
      time_sum += duration;
      std::printf("trial %3d seed %llu goal (%.1f, %.1f): %-12s final distance %.2f m after %.1f s\n", count,
                  static_cast<unsigned long long>(trial_seed), goal.x(), goal.y(),
                  sim::to_string(world->episode().phase), distance, duration);
      std::fflush(stdout);
    }
    const double mean = goal_distance_sum / trials_per_goal;
    std::printf("goal (%.1f, %.1f): success %d/%d (%.1f%%), final distance %.3f +- %.3f m\n", goal.x(), goal.y(),
                goal_successes, trials_per_goal, 100.0 * goal_successes / trials_per_goal, mean,
                std::sqrt(std::max(0.0, goal_distance_sq / trials_per_goal - mean * mean)));
  }
  std::printf("success %d/%d (%.1f%%), mean final distance %.2f m, mean time %.1f s\n", successes, count,
              100.0 * successes / count, distance_sum / count, time_sum / count);
  if (trace != nullptr) std::fclose(trace);
  return 0;
}
