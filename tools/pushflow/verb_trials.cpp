// pushflow run GRAPH --trials N: N seeded runs for every combination of the graph's experiment sweeps, with the
// figures nodes record (ctx.record_metric) aggregated per combination, as a table and as JSON.
#include "cli.h"

#include <pushflow/runtime/executor.h>
#include <pushflow/runtime/graph_file.h>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

namespace pushflow::cli {
namespace {

struct Trial {
  std::string combination;
  uint64_t seed = 0;
  std::string end_reason;
  uint64_t node_errors = 0;
  std::map<std::string, double> metrics;
};

struct Stats {
  double mean = 0, std = 0, min = 0, max = 0;
  size_t n = 0;
};

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  s.min = s.max = v[0];
  for (double x : v) {
    s.mean += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(s.std / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

// Every combination of sweep values, as lists of --set assignments.
std::vector<std::vector<std::string>> combinations(const graph::Experiment& e) {
  std::vector<std::vector<std::string>> out = {{}};
  for (const auto& sweep : e.sweep()) {
    std::vector<std::vector<std::string>> next;
    for (const auto& base : out)
      for (const auto& v : sweep.values()) {
        auto c = base;
        for (const auto& key : sweep.key()) c.push_back(key + "=" + v);
        next.push_back(std::move(c));
      }
    out = std::move(next);
  }
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s.empty() ? "(no sweep)" : s;
}

std::map<std::string, std::vector<double>> by_metric(const std::vector<Trial>& trials, const std::string& combination) {
  std::map<std::string, std::vector<double>> m;
  for (const auto& t : trials)
    if (t.combination == combination)
      for (const auto& [k, v] : t.metrics) m[k].push_back(v);
  return m;
}

}  // namespace

int run_trials(const Args& args) {
  const int trials_per_combination = args.trials;
  runtime::GraphFile file;
  if (args.target.empty()) {
    std::cerr << "pushflow run: missing GRAPH\n";
    return kUsage;
  }
  if (const Status s = runtime::load_graph_file(args.target, &file); !s.ok()) {
    std::cerr << s.message() << "\n";
    return kInvalid;
  }
  // The first trial's seed is the graph's, after the command line's overrides (--set executor.seed=N).
  for (const std::string& assignment : args.sets) {
    if (const Status s = runtime::apply_override(assignment, &file); !s.ok()) {
      std::cerr << s.message() << "\n";
      return kInvalid;
    }
  }
  const uint64_t base_seed = file.graph.executor().seed();
  const auto combos = combinations(file.graph.experiment());
  const size_t total = combos.size() * static_cast<size_t>(trials_per_combination);
  spdlog::set_level(std::max(spdlog::get_level(), spdlog::level::warn));  // one line per trial is enough
  std::vector<Trial> trials;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& combo : combos) {
    for (int i = 0; i < trials_per_combination; ++i) {
      Trial t;
      t.combination = join(combo);
      t.seed = base_seed + static_cast<uint64_t>(i);
      Args trial_args = args;
      for (const auto& c : combo) trial_args.sets.push_back(c);
      trial_args.sets.push_back("executor.seed=" + std::to_string(t.seed));
      LoadedGraph g;
      if (const int rc = load_graph(trial_args, &g); rc != kOk) return rc;
      runtime::Executor executor(&g.graph);
      runtime::RunReport report;
      const Status s = executor.run({}, &report);
      t.end_reason = s.ok() ? report.end_text() : "failed: " + s.message();
      t.node_errors = report.node_errors();
      t.metrics = report.metrics;
      trials.push_back(std::move(t));
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = elapsed / static_cast<double>(trials.size()) * static_cast<double>(total - trials.size());
      const int width = 30, filled = static_cast<int>(width * trials.size() / total);
      std::fprintf(stderr, "%s  [%.*s%*s] %zu/%zu trials, %.0f s elapsed, ~%.0f s left", isatty(2) ? "\r" : "",
                   filled, "==============================", width - filled, "", trials.size(), total, elapsed, eta);
      if (!isatty(2)) std::fputc('\n', stderr);
      std::fflush(stderr);
    }
  }
  std::fputc('\n', stderr);

  for (const auto& combo : combos) {
    const std::string name = join(combo);
    std::cout << "\n" << args.target << ": " << trials_per_combination << " trials, " << name << "\n";
    const auto metrics = by_metric(trials, name);
    int width = 36;  // the metric column: a long name still leaves a space before n
    for (const auto& [metric, values] : metrics) width = std::max(width, static_cast<int>(metric.size()) + 1);
    std::cout << std::left << std::setw(width) << "metric" << std::right << std::setw(6) << "n" << std::setw(12)
              << "mean" << std::setw(12) << "std" << std::setw(12) << "min" << std::setw(12) << "max" << "\n";
    for (const auto& [metric, values] : metrics) {
      const Stats s = stats_of(values);
      std::cout << std::left << std::setw(width) << metric << std::right << std::setw(6) << s.n << std::fixed
                << std::setprecision(4) << std::setw(12) << s.mean << std::setw(12) << s.std << std::setw(12) << s.min
                << std::setw(12) << s.max << "\n";
    }
    std::map<std::string, int> reasons;  // "stopped by world: trial 0 success at ..." counts as "stopped by world"
    for (const auto& t : trials)
      if (t.combination == name) ++reasons[t.end_reason.substr(0, t.end_reason.find(':'))];
    std::cout << "end of run:";
    for (const auto& [r, n] : reasons) std::cout << " " << r << " x" << n;
    std::cout << "\n";
  }

  if (const std::string& path = args.trials_json_path; !path.empty()) {
    std::ofstream o(path);
    if (!o) {
      std::cerr << "pushflow run: cannot write " << path << "\n";
      return kRunFailed;
    }
    o << "{\n  \"graph\": \"" << args.target << "\",\n  \"trials_per_combination\": " << trials_per_combination
      << ",\n  \"combinations\": [\n";
    for (size_t c = 0; c < combos.size(); ++c) {
      const std::string name = join(combos[c]);
      o << "    {\"sweep\": \"" << name << "\", \"summary\": {";
      bool first = true;
      for (const auto& [metric, values] : by_metric(trials, name)) {
        const Stats s = stats_of(values);
        o << (first ? "" : ", ") << "\"" << metric << "\": {\"n\": " << s.n << ", \"mean\": " << s.mean
          << ", \"std\": " << s.std << ", \"min\": " << s.min << ", \"max\": " << s.max << "}";
        first = false;
      }
      o << "}, \"trials\": [";
      bool first_trial = true;
      for (const auto& t : trials) {
        if (t.combination != name) continue;
        o << (first_trial ? "" : ", ") << "{\"seed\": " << t.seed << ", \"end\": \"" << t.end_reason
          << "\", \"node_errors\": " << t.node_errors;
        for (const auto& [k, v] : t.metrics) o << ", \"" << k << "\": " << v;
        o << "}";
        first_trial = false;
      }
      o << "]}" << (c + 1 < combos.size() ? "," : "") << "\n";
    }
    o << "  ]\n}\n";
    std::cout << "wrote " << path << "\n";
  }
  return kOk;
}

}  // namespace pushflow::cli
