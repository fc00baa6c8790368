// pushflow-evaluate-mppi: closed-loop pushing trials in the simulated world with the MPPI controller fed by the
// ground-truth state (the "MoCap" baseline), to measure what a trained model is worth to the controller.
// Success as in the thesis: the push ends (the controller stops the robot, or the box arrives) with the box within
// the world's success radius (1 m) of the goal, contact kept, within the time limit (30 s).

#include <mppi/mppi.h>
#include <pnn/model_file.h>
#include <sim/push_world.h>
#include <mppi/push_rollout.h>
#include <tool_cli.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace {

constexpr const char* kUsage = R"(usage: pushflow-evaluate-mppi --model MODEL.pnn [options]

Runs pushing trials in the simulated world: MPPI (thesis parameters) on the ground-truth state, 10 Hz.
Prints one line per trial and the success rate, mean final distance and mean time.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace pushflow;
  namespace cli = pushflow::tool_cli;
  std::string model_path;
  int trials_per_goal = 10, samples = 150, smoothing = 1;
  uint64_t first_seed = 5000;
  double temperature = 0.3;
  std::string propagation = "mean";
  mppi::PushTask task;
  sim::PushWorldConfig world_config;
  std::string trace_path;
  Eigen::Vector2f sigma = mppi::MppiOptions().noise_sigma;
  std::vector<Eigen::Vector2d> goals;
  CLI::App app{"", "pushflow-evaluate-mppi"};
  cli::configure(&app, kUsage);
  app.add_option("--model", model_path, "dynamics model (required)")->option_text("FILE")->required();
  app.add_option("--trials", trials_per_goal, "trials per goal (default 10)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000000));
  app.add_option("--seed", first_seed, "first trial seed (default 5000)")
      ->option_text("S")
      ->transform(cli::Integer<uint64_t>(0, 1000000000000000000));
  std::vector<std::string> goal_texts;
  app.add_option("--goal", goal_texts, "a goal; may be repeated (default: 5,0 and 4,2)")
      ->option_text("X,Y")
      ->allow_extra_args(false)
      ->take_all()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const size_t comma = text.find(',');
            std::string x = text.substr(0, comma), y = comma == std::string::npos ? "" : text.substr(comma + 1);
            const CLI::Validator number = cli::Number();
            return comma != std::string::npos && number(x).empty() && number(y).empty()
                       ? ""
                       : "needs X,Y (two numbers), got '" + text + "'";
          },
          "X,Y"));
  app.add_option("--samples", samples, "MPPI samples (default 150)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000000));
  app.add_option("--temperature", temperature, "MPPI lambda (default 0.3)")
      ->option_text("X")
      ->transform(cli::Number());
  app.add_option("--propagation", propagation, "mean, ts1 or tsinf (default mean)")
      ->option_text("P")
      ->transform(cli::OneOf({"mean", "ts1", "tsinf"}));
  // Floats: cost weights, stop rule, sampling noise.
  const std::vector<std::tuple<const char*, float*, const char*, const char*>> floats = {
      {"--cost-goal", &task.weights.goal, "X", "MPPI cost weights (defaults as the mppi plugin's)"},
      {"--cost-terminal", &task.weights.terminal_goal, "X", "MPPI cost weight (default: the mppi plugin's)"},
      {"--cost-control", &task.weights.control, "X", "MPPI cost weight (default: the mppi plugin's)"},
      {"--cost-contact", &task.weights.contact, "X", "MPPI cost weight (default: the mppi plugin's)"},
      {"--cost-alignment", &task.weights.alignment, "X", "MPPI cost weight (default: the mppi plugin's)"},
      {"--cost-disagreement", &task.weights.disagreement, "X", "MPPI cost weight (default: the mppi plugin's)"},
      {"--goal-tolerance", &task.stop.goal_tolerance_m, "M",
       "the controller stops with the box this near the goal (default 0.1)"},
      {"--give-up-radius", &task.stop.give_up_radius_m, "M",
       "... or this near when its plan brings the box no closer (default 0.5)"},
      {"--min-progress", &task.stop.min_progress_m, "M", "... closer by at least this much (default 0.02)"},
      {"--lateral-tolerance", &task.lateral_tolerance_m, "M",
       "free sideways drift of the box on the bumper (default 0.1)"},
      {"--sigma-v", &sigma.x(), "X", "sampling noise of v (default 0.15 m/s)"},
      {"--sigma-w", &sigma.y(), "X", "sampling noise of w (default 0.3 rad/s)"}};
  for (const auto& [flag, value, value_name, doc] : floats) {
    app.add_option(flag, *value, doc)->option_text(value_name)->transform(cli::Number());
  }
  app.add_option("--smoothing", smoothing, "odd moving-average window over the plan (default 1: off)")
      ->option_text("N")
      ->transform(cli::Integer(-999, 999));
  app.add_option("--success-radius", world_config.episode.success_radius_m,
                 "a finished push within this distance is a success (default 1.0)")
      ->option_text("M")
      ->transform(cli::Number());
  app.add_option("--trace", trace_path,
                 "write every control step as CSV (trial, t, robot x y theta, box x y theta, v, w)")
      ->option_text("FILE");
  if (const int rc = cli::parse(&app, "pushflow-evaluate-mppi", argc, argv); rc >= 0) return rc;
  for (const std::string& text : goal_texts) {  // each checked to be X,Y above
    const size_t comma = text.find(',');
    goals.emplace_back(std::strtod(text.substr(0, comma).c_str(), nullptr),
                       std::strtod(text.substr(comma + 1).c_str(), nullptr));
  }
  mppi::MppiOptions options;
  options.num_samples = samples;
  options.temperature = temperature;
  options.smoothing_window = smoothing;
  options.noise_sigma = sigma;
  Status valid = options.validate();
  if (!valid.ok()) {
    std::cerr << "pushflow-evaluate-mppi: " << valid.message() << "\n";
    return pushflow::tool_cli::kUsageError;  // the MPPI options come from the command line
  }
  if (goals.empty()) goals = {{5.0, 0.0}, {4.0, 2.0}};
  pnn::Propagation mode;
  if (!pnn::parse_propagation(propagation, &mode)) {
    std::cerr << "pushflow-evaluate-mppi: --propagation must be mean, ts1 or tsinf\n";
    return pushflow::tool_cli::kUsageError;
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
