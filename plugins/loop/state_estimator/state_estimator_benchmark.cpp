// What the state estimator costs and what its warm-up gate buys. Prints:
//   1. time per measurement (predict, gate, update) of each filter, mean, median and 99th percentile;
//   2. for start-ups whose first pose estimates are off (as the thesis saw), the largest object speed that leaves
//      the node, with the warm-up gate and without it.
//
//   build/<dir>/bin/state_estimator_benchmark

#include "pose_tracker.h"

#include <pushflow/planar_pose.h>
#include <pushflow/testing/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace pushflow;
using namespace pushflow::estimator;

namespace {

const char* name_of(filters::FilterKind kind) {
  return kind == filters::FilterKind::kConstantVelocityKf ? "kf" : "ukf";
}

// A box pushed on a gentle arc (0.3 m/s, 0.2 rad/s), measured at rate_hz with 1 cm / 0.03 rad noise.
Eigen::Vector3d true_pose(double t_s) {
  const double speed = 0.3, omega = 0.2, radius = speed / omega;
  return {radius * std::sin(omega * t_s), radius * (1.0 - std::cos(omega * t_s)), omega * t_s};
}

void time_per_update(filters::FilterKind kind, const testing::BenchmarkTable* table) {
  PoseTrackerOptions options;
  options.filter = kind;
  PoseTracker tracker(options);
  std::mt19937 rng(1);
  std::normal_distribution<double> unit(0.0, 1.0);
  testing::BenchmarkOptions timing;
  timing.warmup = 0;  // every measurement of the run counts, the filter's first ones included
  timing.iterations = 20000;
  const double rate_hz = 120.0;
  double t = 0;
  Eigen::Vector3d z;
  const testing::Timing update = testing::time_calls(
      timing,
      [&](int k) {
        t = k / rate_hz;
        const Eigen::Vector3d truth = true_pose(t);
        z = {truth(0) + 0.01 * unit(rng), truth(1) + 0.01 * unit(rng), wrap_angle(truth(2) + 0.03 * unit(rng))};
      },
      [&](int) { tracker.add_measurement(static_cast<int64_t>(t * 1e9), z); });
  table->row({name_of(kind), testing::cell(1e3 * update.mean_ms, 2), testing::cell(1e3 * update.p50_ms, 2),
              testing::cell(1e3 * update.p99_ms, 2), std::to_string(update.iterations)});
}

// Largest speed (m/s) that leaves the node over the first 3 s of a start-up at 8 Hz whose first `bad` pose
// estimates are off by up to 15 cm / 0.3 rad; velocities of not-ready estimates leave as 0.
double worst_emitted_speed(const PoseTrackerOptions& options, uint32_t seed) {
  PoseTracker tracker(options);
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> off(-0.15, 0.15);
  const int bad = 1 + static_cast<int>(rng() % 2);
  double worst = 0.0;
  for (int k = 0; k < 24; ++k) {
    const double t = k / 8.0;
    const Eigen::Vector3d truth = true_pose(t);
    Eigen::Vector3d z(truth(0) + 0.01 * unit(rng), truth(1) + 0.01 * unit(rng), truth(2) + 0.03 * unit(rng));
    if (k < bad) z += Eigen::Vector3d(off(rng), off(rng), 2.0 * off(rng));
    z(2) = wrap_angle(z(2));
    if (!has_estimate_at_measurement(tracker.add_measurement(static_cast<int64_t>(t * 1e9), z))) continue;
    if (tracker.ready()) worst = std::max(worst, tracker.estimate().velocity.head<2>().norm());
  }
  return worst;
}

void startup(filters::FilterKind kind) {
  PoseTrackerOptions plain;  // the bare filter: no gate, no warm-up, no plausibility limit
  plain.filter = kind;
  plain.gate_chi2 = 1e12;
  plain.warmup_count = 0;
  plain.max_speed_mps = plain.max_omega_radps = 1e12;
  PoseTrackerOptions gate_only = plain;
  gate_only.gate_chi2 = PoseTrackerOptions().gate_chi2;
  PoseTrackerOptions defaults;  // gate, warm-up of 6, plausibility limits
  defaults.filter = kind;
  const struct {
    const char* label;
    PoseTrackerOptions options;
  } variants[] = {{"no gate, no warm-up", plain}, {"gate, no warm-up", gate_only}, {"defaults", defaults}};

  const int trials = 500;
  for (const auto& v : variants) {
    std::vector<double> worst;
    for (int i = 0; i < trials; ++i) worst.push_back(worst_emitted_speed(v.options, 100 + i));
    std::sort(worst.begin(), worst.end());
    const int over = static_cast<int>(std::count_if(worst.begin(), worst.end(), [](double x) { return x > 0.6; }));
    std::printf("%-4s %-20s largest emitted speed: median %.2f m/s, max %.2f m/s; %3d/%d start-ups emit > 0.6 m/s "
                "(true speed 0.30)\n",
                name_of(kind), v.label, worst[worst.size() / 2], worst.back(), over, trials);
  }
}

}  // namespace

int main() {
  const testing::BenchmarkTable table({"filter", "mean us", "p50 us", "p99 us", "measurements"});
  for (auto kind : {filters::FilterKind::kConstantVelocityKf, filters::FilterKind::kBodyVelocityUkf}) {
    time_per_update(kind, &table);
  }
  std::printf("\n");
  for (auto kind : {filters::FilterKind::kConstantVelocityKf, filters::FilterKind::kBodyVelocityUkf}) startup(kind);
  return 0;
}
