// The WALL clock: this thread ticks sources in real time and sleeps in between; the arena's workers do the firing.
// Outputs are delivered at once (executor_delivery.cpp). A source parked behind a full BLOCK queue for longer than
// executor.stall_timeout_s (10 s by default), with nothing in flight, is a stall.
#include "executor_internal.h"

#include <algorithm>

namespace pushflow::runtime::internal {

void GraphRun::run_wall(const RunOptions& options, RunReport* report) {
  const int64_t end_ns = duration_ns();
  const double stall_s = graph->executor.stall_timeout_s() > 0 ? graph->executor.stall_timeout_s() : 10.0;
  const int64_t stall_ns = static_cast<int64_t>(stall_s * 1e9);
  schedule_first_ticks();
  ProgressThrottle progress(options, end_ns);
  int64_t parked_since = -1;

  for (;;) {
    if (stop_condition(options, report)) break;
    const int64_t t = now();
    if (end_ns > 0 && t >= end_ns) {
      report->end_reason = EndReason::kDuration;
      break;
    }
    tick_sources_due(t);
    progress.update(t);

    std::unique_lock<std::mutex> lock(tick_mu);
    if (parked.empty()) {
      parked_since = -1;
    } else if (parked_since < 0) {
      parked_since = t;
    } else if (t - parked_since > stall_ns && in_flight.load() == 0) {
      report->end_reason = EndReason::kStalled;
      report->stall_report =
          "no progress for " + std::to_string(stall_s) + " s: a source is held back by a full BLOCK queue\n";
      break;
    }
    if (ticks.empty() && parked.empty() && in_flight.load() == 0 &&
        std::all_of(nodes.begin(), nodes.end(), [](const auto& n) { return !n->is_source || n->source_done; })) {
      report->end_reason = EndReason::kEndOfStream;
      break;
    }
    // Sleep until the next tick (or a wake-up: a stop request, a source finished, a queue drained).
    int64_t wait_ns = parked.empty() ? 20'000'000 : 1'000'000;
    if (!ticks.empty()) wait_ns = std::min(wait_ns, ticks.top().time_ns - t);
    if (wait_ns > 0) tick_cv.wait_for(lock, std::chrono::nanoseconds(wait_ns));
  }
}

}  // namespace pushflow::runtime::internal
