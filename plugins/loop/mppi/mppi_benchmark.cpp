// mppi_benchmark: the cost of one MPPI iteration of the pushing controller at the thesis parameters (H = 20, K = 150,
// ensemble of 3), on one core, next to what Eigen's GEMM alone achieves on the same matrix shapes.
//
//   mppi_benchmark [MODEL.pnn]  default: the shipped model; a random 64-64-64 ensemble if it is missing
//
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), medians over many repeats, so that other processes on a
// busy machine do not inflate them; on an idle machine they equal wall-clock times.

#include "mppi/push_rollout.h"

#include <mppi/mppi.h>
#include <pushflow/assets.h>
#include <pnn/model_file.h>
#include <pushflow/testing/benchmark.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

using pushflow::mppi::Mppi;
using pushflow::mppi::MppiOptions;
using pushflow::mppi::PushRolloutEvaluator;
namespace pnn = pushflow::pnn;
namespace bench = pushflow::testing;

bench::BenchmarkOptions thread_cpu(int warmup, int repeats) {
  bench::BenchmarkOptions options;
  options.warmup = warmup;
  options.iterations = repeats;
  options.clock = bench::BenchmarkClock::kThreadCpu;
  return options;
}

// One MPPI iteration (optimize + shift), after three optimize calls of warm-up.
bench::Timing time_iteration(const pnn::Ensemble& model, pnn::Propagation mode, int samples, int repeats) {
  MppiOptions options;
  options.num_samples = samples;
  Mppi controller(options);
  PushRolloutEvaluator evaluator(&model, mode, 3);
  pushflow::mppi::PushState state;
  state << 0, 0, 0, 0.3f, 0, 0.6f, 0, 0, 0.3f, 0, 0;
  evaluator.set_state(state);
  for (int i = 0; i < 3; ++i) controller.optimize(evaluator);
  return bench::time_calls(thread_cpu(0, repeats), [&](int) {
    controller.optimize(evaluator);
    controller.shift();
  });
}

// What Eigen's GEMM takes for the layer products of one iteration: per step and member, W (out x in) times
// X (in x K), for every layer, at the same shapes the network uses.
bench::Timing time_gemms(const pnn::Ensemble& model, int samples, int horizon, int repeats) {
  const auto& layers = model.members.front().net.layers();
  std::vector<Eigen::MatrixXf> weights, inputs, outputs;
  for (const auto& layer : layers) {
    weights.push_back(Eigen::MatrixXf::Random(layer.weight.rows(), layer.weight.cols()));
    inputs.push_back(Eigen::MatrixXf::Random(layer.weight.cols(), samples));
    outputs.push_back(Eigen::MatrixXf(layer.weight.rows(), samples));
  }
  const int products = horizon * model.num_members();
  const bench::Timing timing = bench::time_calls(thread_cpu(0, repeats), [&](int) {
    for (int p = 0; p < products; ++p) {
      for (size_t l = 0; l < layers.size(); ++l) outputs[l].noalias() = weights[l] * inputs[l];
    }
  });
  volatile float sink = outputs.back()(0, 0);
  (void)sink;
  return timing;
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
  std::printf("iteration and GEMM-only: mean / p50 / p99 ms; GFLOP/s from the p50\n");
  const bench::BenchmarkTable table(
      {"samples", "mode", "iteration ms", "network GFLOP/s", "GEMM-only ms", "GEMM GFLOP/s"});
  for (int samples : {150, 500, 2000}) {
    for (pnn::Propagation mode : {pnn::Propagation::kMean, pnn::Propagation::kTs1, pnn::Propagation::kTsInf}) {
      if (samples != 150 && mode != pnn::Propagation::kMean) continue;
      const int repeats = samples <= 150 ? 200 : samples <= 500 ? 50 : 15;
      // Mean mode pushes K columns through every member, the sampling modes K particles per member: the same work.
      const double flops = 2.0 * model.macs_per_column() * samples * model.num_members() * horizon;
      const bench::Timing iteration = time_iteration(model, mode, samples, repeats);
      const bench::Timing gemm = time_gemms(model, samples, horizon, repeats);
      table.row({std::to_string(samples), pnn::to_string(mode), bench::timing_cell(iteration),
                 bench::cell(flops / iteration.p50_ms * 1e-6, 1), bench::timing_cell(gemm),
                 bench::cell(flops / gemm.p50_ms * 1e-6, 1)});
    }
  }
  return 0;
}
