// pushflow-train-pnn: trains the box dynamics ensemble on step logs and reports its one-step and open-loop
// prediction errors on held-out episodes.

#include <pnn/evaluation.h>
#include <pnn/model_file.h>
#include <pnn/step_log.h>
#include <pnn/trainer.h>

#include <tool_cli.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char* kUsage = R"(usage: pushflow-train-pnn --out MODEL.pnn [options] LOG.csv [LOG.csv ...]
       pushflow-train-pnn --evaluate MODEL.pnn [--eval-steps N] LOG.csv [LOG.csv ...]

Trains a probabilistic ensemble (Gaussian NLL, Adam, one bootstrap resample per member) on step logs
(episode,t_s,rx,ry,rtheta,rv,rw,ox,oy,otheta,ovx,ovy,oomega,u_v,u_w). Whole episodes are held out for
validation; the model with the best validation loss is kept. At the end it prints the one-step and open-loop
prediction errors on the held-out episodes. With --evaluate it only prints the errors of MODEL on the logs.)";

struct Options {
  std::string out, evaluate;
  std::vector<std::string> logs;
  double val_fraction = 0.15;
  int epochs = 60, patience = 12, eval_steps = 20;
  double dt_s = 0.1;
  pushflow::pnn::TrainOptions train;
  std::string command_line;
};

bool parse_widths(const std::string& text, std::vector<int>* widths) {
  widths->clear();
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const long w = std::strtol(item.c_str(), &end, 10);
    if (end == item.c_str() || *end != '\0' || w < 1 || w > 4096) return false;
    widths->push_back(static_cast<int>(w));
  }
  return !widths->empty();
}

// Parses the command line into o; returns -1 to go on, else the exit code (0 after --help, 1 on bad input).
int parse_args(int argc, char** argv, Options* o) {
  namespace cli = pushflow::tool_cli;
  for (int i = 0; i < argc; ++i) o->command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"", "pushflow-train-pnn"};
  cli::configure(&app, kUsage);
  app.add_option("LOG.csv", o->logs)->option_text("LOG.csv");
  app.add_option("--out", o->out, "model file to write")->option_text("FILE");
  app.add_option("--evaluate", o->evaluate, "evaluate this model instead of training")->option_text("FILE");
  app.add_option("--val-fraction", o->val_fraction, "fraction of episodes held out (default 0.15)")
      ->option_text("F")
      ->transform(cli::Number(0.0, 1.0, true));
  app.add_option("--epochs", o->epochs, "training epochs at most (default 60)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000000));
  app.add_option("--patience", o->patience, "stop after N epochs without a better validation loss (default 12)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000000));
  app.add_option("--members", o->train.num_members, "ensemble size (default 3)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000));
  app.add_option_function<std::string>(
         "--hidden",
         [o](const std::string& text) { parse_widths(text, &o->train.hidden); },
         "hidden layer widths (default 64,64,64)")
      ->option_text("W,W,...")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            std::vector<int> widths;
            return parse_widths(text, &widths) ? "" : "needs comma-separated widths in 1..4096, e.g. 64,64,64";
          },
          "W,W,..."));
  app.add_option_function<std::string>(
         "--activation", [o](const std::string& text) { pushflow::pnn::parse_activation(text, &o->train.activation); },
         "relu, tanh or silu (default silu)")
      ->option_text("A")
      ->check(cli::OneOf({"relu", "tanh", "silu"}));
  app.add_option("--batch", o->train.batch_size, "minibatch size (default 256)")
      ->option_text("N")
      ->transform(cli::Integer<decltype(o->train.batch_size)>(1, 1 << 24));
  app.add_option("--lr", o->train.learning_rate, "Adam learning rate (default 0.001)")
      ->option_text("X")
      ->transform(cli::Number(0.0, 10.0, true));
  app.add_option("--weight-decay", o->train.weight_decay, "L2 on weights (default 1e-5)")
      ->option_text("X")
      ->transform(cli::Number(0.0, 10.0));
  app.add_flag_callback("--no-bootstrap", [o] { o->train.bootstrap = false; },
                        "every member trains on all training data");
  app.add_option("--dt", o->dt_s, "control step of the logs in seconds (default 0.1)")
      ->option_text("S")
      ->transform(cli::Number(0.0, 1e6, true));
  app.add_option("--eval-steps", o->eval_steps, "open-loop horizon of the final report (default 20)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000000));
  app.add_option("--seed", o->train.seed, "seed of the split, the initialization and the batches (default 1)")
      ->option_text("S")
      ->transform(cli::Integer<uint64_t>(0, std::numeric_limits<uint64_t>::max()));
  if (const int rc = cli::parse(&app, "pushflow-train-pnn", argc, argv); rc >= 0) return rc;
  std::string error;
  if (o->logs.empty()) error = "no step logs given";
  else if (o->out.empty() == o->evaluate.empty()) error = "give exactly one of --out and --evaluate";
  else if (!(o->val_fraction < 1)) error = "--val-fraction must be in (0, 1)";
  else error = o->train.check();
  if (error.empty()) return -1;
  std::cerr << "pushflow-train-pnn: " << error << "\nsee pushflow-train-pnn --help\n";
  return cli::kUsageError;
}

std::string describe(const pushflow::pnn::PredictionError& e, int steps) {
  char line[256];
  std::snprintf(line, sizeof line,
                "%2d-step: position error mean %.4f m, median %.4f m, yaw error mean %.4f rad over %lld predictions "
                "(box-stays-still baseline %.4f m)",
                steps, e.mean_position_m, e.median_position_m, e.mean_yaw_rad, e.count, e.still_mean_position_m);
  return line;
}

// The report of a model on held-out trajectories, one line per horizon and robot model; returns the text.
std::string report(const pushflow::pnn::Ensemble& model, const std::vector<pushflow::pnn::Trajectory>& trajectories,
                   int steps) {
  using pushflow::pnn::RobotInRollout;
  std::string text;
  text += describe(pushflow::pnn::open_loop_error(model, trajectories, 1), 1) + "\n";
  text += describe(pushflow::pnn::open_loop_error(model, trajectories, steps), steps) + ", robot replayed from the log\n";
  text += describe(pushflow::pnn::open_loop_error(model, trajectories, steps, RobotInRollout::kUnicycle), steps) +
          ", robot rolled out as a unicycle\n";
  std::fputs(text.c_str(), stdout);
  return text;
}

int fail(const std::string& message) {
  std::cerr << "pushflow-train-pnn: " << message << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushflow;
  Options options;
  if (const int rc = parse_args(argc, argv, &options); rc >= 0) return rc;
  std::vector<pnn::Trajectory> trajectories;
  Status s = pnn::read_step_logs(options.logs, options.dt_s, &trajectories);
  if (!s.ok()) return fail(s.message());
  if (trajectories.size() < 2) return fail("the logs hold fewer than two trajectories; nothing to hold out");

  if (!options.evaluate.empty()) {
    pnn::Ensemble model;
    s = pnn::load_model(options.evaluate, &model);
    if (!s.ok()) return fail(s.message());
    report(model, trajectories, options.eval_steps);
    return 0;
  }

  // Hold out whole trajectories, so validation sees pushes the model never trained on.
  std::mt19937_64 rng(options.train.seed);
  std::shuffle(trajectories.begin(), trajectories.end(), rng);
  const size_t held = std::max<size_t>(1, static_cast<size_t>(options.val_fraction * trajectories.size()));
  const std::vector<pnn::Trajectory> validation(trajectories.begin(), trajectories.begin() + held);
  const std::vector<pnn::Trajectory> training(trajectories.begin() + held, trajectories.end());
  const pnn::Transitions train = pnn::transitions_of(training), val = pnn::transitions_of(validation);
  std::printf("data: %zu trajectories, %ld training transitions, %ld held-out transitions in %zu trajectories\n",
              trajectories.size(), static_cast<long>(train.size()), static_cast<long>(val.size()), validation.size());
  if (train.size() < options.train.batch_size) return fail("fewer training transitions than one batch");

  pnn::Trainer trainer(options.train, train);
  pnn::Ensemble best = trainer.model();
  float best_val = trainer.nll(val);
  int best_epoch = 0;
  std::printf("epoch   0  validation NLL %.4f\n", best_val);
  const auto start = std::chrono::steady_clock::now();
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    const float train_loss = trainer.train_epoch();
    const float val_loss = trainer.nll(val);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool better = val_loss < best_val;
    if (better) {
      best_val = val_loss;
      best = trainer.model();
      best_epoch = epoch;
    }
    std::printf("epoch %3d  training NLL %.4f  validation NLL %.4f%s  (%.1f s)\n", epoch, train_loss, val_loss,
                better ? " *" : "", elapsed);
    std::fflush(stdout);
    if (epoch - best_epoch >= options.patience) {
      std::printf("no better validation loss for %d epochs: stopping\n", options.patience);
      break;
    }
  }
  std::printf("held-out episodes, model of epoch %d:\n", best_epoch);
  const std::string errors = report(best, validation, options.eval_steps);
  best.step_s = options.dt_s;
  best.note = "trained by: " + options.command_line + "\nbest epoch " + std::to_string(best_epoch) +
              ", validation NLL " + std::to_string(best_val) + "\nheld-out episodes:\n" + errors;
  s = pnn::save_model(best, options.out);
  if (!s.ok()) return fail(s.message());
  std::printf("wrote %s\n", options.out.c_str());
  return 0;
}
