// The SIM clock: virtual time jumps from event to event (a source tick, a delivery, the end of charged compute).
// Each instant runs source ticks, then delta cycles: the outputs of one cycle are sorted by (producer, firing,
// order) and delivered together before the next, so results do not depend on the number of threads.
#include "executor_internal.h"

#include <algorithm>

namespace pushflow::runtime::internal {

void GraphRun::flush_pending() {
  std::lock_guard<std::mutex> lock(pending_mu);
  for (Delivery& d : pending) future.push(std::move(d));
  pending.clear();
}

void GraphRun::deliver_due(int64_t t_ns) {
  flush_pending();
  std::vector<int> to_wake;
  while (!future.empty() && future.top().time_ns <= t_ns) {
    const Delivery d = future.top();
    future.pop();
    if (d.port < 0) {
      to_wake.push_back(d.producer);
      continue;
    }
    for (const Subscriber& s : nodes[d.producer]->outputs[d.port].subscribers) {
      push_to(s, d.packet, wall_ns());
      to_wake.push_back(s.node);
    }
  }
  // Wake only after every packet of this cycle is queued, so firings never see a partial cycle.
  std::sort(to_wake.begin(), to_wake.end());
  to_wake.erase(std::unique(to_wake.begin(), to_wake.end()), to_wake.end());
  for (int i : to_wake) wake(*nodes[i]);
}

// The time of the next event: a pending or future delivery, or a source tick. None: nothing will ever happen.
std::optional<int64_t> GraphRun::next_sim_event() {
  std::optional<int64_t> t;
  {
    std::lock_guard<std::mutex> lock(pending_mu);
    for (const Delivery& d : pending) t = std::min(t.value_or(d.time_ns), d.time_ns);
  }
  if (!future.empty()) t = std::min(t.value_or(future.top().time_ns), future.top().time_ns);
  std::lock_guard<std::mutex> lock(tick_mu);
  if (!ticks.empty()) t = std::min(t.value_or(ticks.top().time_ns), ticks.top().time_ns);
  return t;
}

// One instant: source ticks, then delta cycles until nothing more happens at this time. The sources must all have
// finished before the first delivery, so that everything they emit at this instant arrives in one cycle (a consumer
// must never see one source's packet at t without another's at the same t).
void GraphRun::run_instant(int64_t now_ns) {
  tick_sources_due(now_ns);
  flow->wait_for_all();
  deliver_due(now_ns);
  flow->wait_for_all();
  for (;;) {
    bool more = false;
    {
      std::lock_guard<std::mutex> lock(pending_mu);
      for (const Delivery& d : pending) more = more || d.time_ns <= now_ns;
    }
    more = more || (!future.empty() && future.top().time_ns <= now_ns);
    const bool parked_now = any_parked();
    if (more) deliver_due(now_ns);
    const bool ticked = parked_now && tick_sources_due(now_ns);
    if (!more && !ticked) {
      flush_pending();
      return;
    }
    flow->wait_for_all();
  }
}

void GraphRun::run_sim(const RunOptions& options, RunReport* report) {
  const int64_t end_ns = duration_ns();
  schedule_first_ticks();
  ProgressThrottle progress(options, end_ns);
  for (;;) {
    if (stop_condition(options, report)) break;
    const std::optional<int64_t> t = next_sim_event();
    if (!t) {
      if (any_parked()) {
        report->end_reason = EndReason::kStalled;
        report->stall_report = "no node can make progress: a source is held back by a full BLOCK queue\n";
      } else {
        report->end_reason = EndReason::kEndOfStream;
      }
      break;
    }
    if (end_ns > 0 && *t > end_ns) {
      sim_now = end_ns;
      report->end_reason = EndReason::kDuration;
      break;
    }
    sim_now = std::max(sim_now.load(), *t);
    const int64_t now_ns = sim_now;
    run_instant(now_ns);
    progress.update(now_ns);
  }

  // Drain: deliver what is already on its way (no more source ticks), bounded so a loop cannot spin forever.
  for (int cycles = 0; cycles < 100000; ++cycles) {
    flush_pending();
    if (future.empty()) break;
    const int64_t t = future.top().time_ns;
    if (end_ns > 0 && t > end_ns) break;
    sim_now = std::max(sim_now.load(), t);
    deliver_due(sim_now);
    flow->wait_for_all();
  }
}

}  // namespace pushflow::runtime::internal
