// Source ticks, shared by the SIM and WALL loops. Every source is ticked at 0, then whenever its last firing asked
// (schedule_tick). A source due while a BLOCK queue it feeds is full is parked, not ticked, and retried on the next
// pass; the loops tell a stall from parked sources that never get to run.
#include "executor_internal.h"

#include <algorithm>

namespace pushflow::runtime::internal {

void GraphRun::schedule_first_ticks() {
  std::lock_guard<std::mutex> lock(tick_mu);
  for (auto& n : nodes)
    if (n->is_source) ticks.push({0, n->index});
}

// After a source's firing: its next tick, or the end of its stream. Wakes a waiting WALL loop either way.
void GraphRun::schedule_next_tick(NodeRt& source, const std::optional<int64_t>& next) {
  std::lock_guard<std::mutex> lock(tick_mu);
  if (next) ticks.push({*next, source.index});
  else source.source_done = true;
  tick_cv.notify_all();
}

// Ticks the sources due at t, and parked ones that may run now, in node order; parks those still held back.
// Returns true when any was ticked. Called without tick_mu held.
bool GraphRun::tick_sources_due(int64_t t_ns) {
  std::vector<Tick> due;
  {
    std::lock_guard<std::mutex> lock(tick_mu);
    due.swap(parked);
    while (!ticks.empty() && ticks.top().time_ns <= t_ns) {
      due.push_back(ticks.top());
      ticks.pop();
    }
  }
  std::sort(due.begin(), due.end(), [](const Tick& a, const Tick& b) { return a.node < b.node; });
  bool any = false;
  for (const Tick& t : due) {
    NodeRt& n = *nodes[t.node];
    if (blocked_downstream(n)) {
      std::lock_guard<std::mutex> lock(tick_mu);
      parked.push_back(t);
      continue;
    }
    put_token(n, t_ns);
    any = true;
  }
  return any;
}

bool GraphRun::any_parked() {
  std::lock_guard<std::mutex> lock(tick_mu);
  return !parked.empty();
}

void ProgressThrottle::update(int64_t graph_time_ns) {
  if (!options_.progress || wall_ns() - last_wall_ns_ <= 500'000'000) return;
  last_wall_ns_ = wall_ns();
  options_.progress(
      duration_ns_ > 0 ? static_cast<double>(graph_time_ns) / static_cast<double>(duration_ns_) : -1.0,
      graph_time_ns);
}

}  // namespace pushflow::runtime::internal
