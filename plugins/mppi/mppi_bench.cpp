// mppi_bench: the cost of one MPPI iteration of the pushing controller at the thesis parameters (H = 20, K = 150,
// ensemble of 3), on one core, next to what Eigen's GEMM alone achieves on the same matrix shapes.
//
//   mppi_bench [MODEL.pnn]      default: the shipped model; a random 64-64-64 ensemble if it is missing
//
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), medians over many repeats, so that other processes on a
// busy machine do not inflate them; on an idle machine they equal wall-clock times.

#include "mppi/push_rollout.h"

#include <mppi/mppi.h>
#include <pushflow/assets.h>
#include <pushflow/pnn/model_file.h>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

// Seconds of CPU time this thread has used.
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
using pushflow::mppi::Mppi;
using pushflow::mppi::MppiOptions;
using pushflow::mppi::PushRolloutEvaluator;
namespace pnn = pushflow::pnn;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Median seconds of one MPPI iteration (optimize + shift), after warm-up.
double time_iteration(const pnn::Ensemble& model, pnn::Propagation mode, int samples, int repeats) {
  MppiOptions options;
  options.num_samples = samples;
  Mppi controller(options);
  PushRolloutEvaluator evaluator(&model, mode, 3);
  pushflow::mppi::PushState state;
  state << 0, 0, 0, 0.3f, 0, 0.6f, 0, 0, 0.3f, 0, 0;
  evaluator.set_state(state);
  for (int i = 0; i < 3; ++i) controller.optimize(evaluator);
  std::vector<double> seconds;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = thread_seconds();
    controller.optimize(evaluator);
    controller.shift();
    seconds.push_back(thread_seconds() - t0);
  }
  return median(seconds);
}

// Seconds Eigen's GEMM takes for the layer products of one iteration: per step and member, W (out x in) times
// X (in x K), for every layer, at the same shapes the network uses.
double time_gemms(const pnn::Ensemble& model, int samples, int horizon, int repeats) {
  const auto& layers = model.members.front().net.layers();
  std::vector<Eigen::MatrixXf> weights, inputs, outputs;
  for (const auto& layer : layers) {
    weights.push_back(Eigen::MatrixXf::Random(layer.weight.rows(), layer.weight.cols()));
    inputs.push_back(Eigen::MatrixXf::Random(layer.weight.cols(), samples));
    outputs.push_back(Eigen::MatrixXf(layer.weight.rows(), samples));
  }
  const int products = horizon * model.num_members();
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_seconds();
    for (int p = 0; p < products; ++p) {
      for (size_t l = 0; l < layers.size(); ++l) outputs[l].noalias() = weights[l] * inputs[l];
    }
    seconds.push_back(thread_seconds() - t0);
  }
  volatile float sink = outputs.back()(0, 0);
  (void)sink;
  return median(seconds);
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = argc > 1 ? argv[1] : pushflow::asset_path("pnn_box.pnn");
  pnn::Ensemble model;
  const pushflow::Status loaded = pnn::load_model(path, &model);
  if (!loaded.ok()) {
    std::printf("(%s; using a random 64-64-64 ensemble of 3)\n", loaded.message().c_str());
    std::mt19937 rng(1);
    model = pnn::Ensemble::random(3, {64, 64, 64}, pnn::Activation::kSilu, rng);
    path = "random";
  }
  const int horizon = 20;
  std::printf("model: %s, %d members, layers", path.c_str(), model.num_members());
  for (const auto& layer : model.members.front().net.layers())
    std::printf(" %ldx%ld", static_cast<long>(layer.weight.rows()), static_cast<long>(layer.weight.cols()));
  std::printf(", %lld multiply-adds per column\n", model.macs_per_column());
  std::printf("Eigen %d.%d.%d, SIMD: %s, one thread, thread CPU time\n\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
              EIGEN_MINOR_VERSION, Eigen::SimdInstructionSetsInUse());
  std::printf("%-8s %-6s %12s %14s %16s %16s\n", "samples", "mode", "iteration ms", "network GFLOP/s",
              "GEMM-only ms", "GEMM GFLOP/s");
  for (int samples : {150, 500, 2000}) {
    for (pnn::Propagation mode : {pnn::Propagation::kMean, pnn::Propagation::kTs1, pnn::Propagation::kTsInf}) {
      if (samples != 150 && mode != pnn::Propagation::kMean) continue;
      const int repeats = samples <= 150 ? 200 : samples <= 500 ? 50 : 15;
      // Mean mode pushes K columns through every member, the sampling modes K particles per member: the same work.
      const double flops = 2.0 * model.macs_per_column() * samples * model.num_members() * horizon;
      const double iteration = time_iteration(model, mode, samples, repeats);
      const double gemm = time_gemms(model, samples, horizon, repeats);
      std::printf("%-8d %-6s %12.3f %14.1f %16.3f %16.1f\n", samples, pnn::to_string(mode), iteration * 1e3,
                  flops / iteration * 1e-9, gemm * 1e3, flops / gemm * 1e-9);
    }
  }
  return 0;
}
