#include "cli.h"

#include <pushflow/runtime/executor.h>
#include <pushflow/runtime/graph_report.h>

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iostream>

namespace pushflow::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
  if (g_interrupted.exchange(true)) std::_Exit(kInterrupted);  // a second Ctrl-C does not wait for the drain
}

void print_progress(double fraction, int64_t graph_time_ns) {
  const double t_s = static_cast<double>(graph_time_ns) * 1e-9;
  if (fraction < 0) {
    std::fprintf(stderr, "\r  t = %.1f s", t_s);
  } else {
    const int width = 30, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r  [%.*s%*s] %3.0f%%  t = %.1f s", filled, "==============================",
                 width - filled, "", fraction * 100.0, t_s);
  }
  std::fflush(stderr);
}

}  // namespace

int run_verb(const Args& args) {
  if (args.trials > 0) return run_trials(args);
  Args with_duration = args;
  if (!args.duration_s.empty()) with_duration.sets.push_back("executor.duration_s=" + args.duration_s);
  LoadedGraph g;
  int rc = load_graph(with_duration, &g);
  if (rc != kOk) return rc;
  if (args.no_profile) g.graph.profiler.set_disabled(true);

  const bool quiet = args.quiet;
  runtime::RunOptions options;
  options.interrupt = &g_interrupted;
  options.keep_trace = !args.trace_path.empty();
  const bool tty = isatty(STDERR_FILENO);
  if (!quiet) options.progress = [tty](double f, int64_t t) {
    print_progress(f, t);
    if (!tty) std::fputc('\n', stderr);
  };
  std::signal(SIGINT, on_sigint);

  runtime::Executor executor(&g.graph);
  runtime::RunReport report;
  const Status s = executor.run(options, &report);
  std::signal(SIGINT, SIG_DFL);
  if (!quiet && tty) std::fputc('\n', stderr);
  if (!report.nodes.empty() && !quiet) runtime::print_report_table(report, std::cout);
  for (const auto& [path, writer] : {std::pair{args.profile_path, &runtime::write_profile_json},
                                     std::pair{args.trace_path, &runtime::write_trace_json}}) {
    if (path.empty() || report.nodes.empty()) continue;
    const Status w = writer(report, path);
    if (!w.ok()) {
      std::cerr << "pushflow run: " << w.message() << "\n";
      rc = kRunFailed;
    } else if (!quiet) {
      std::cout << "wrote " << path << "\n";
    }
  }
  if (!s.ok()) {
    std::cerr << s.message() << "\n";
    return kRunFailed;
  }
  if (report.end_reason == runtime::EndReason::kInterrupted) return kInterrupted;
  if (report.node_errors() > 0) {
    std::cerr << "pushflow run: nodes reported " << report.node_errors() << " errors (see the log and the table)\n";
    return kRunFailed;
  }
  return rc;
}

}  // namespace pushflow::cli
