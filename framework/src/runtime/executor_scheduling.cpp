// Scheduling: what a token does when it reaches a node. A source fires once per tick; any other node drains its
// aligner, firing as long as its inputs align. Serial nodes (max_concurrency 1) run one drain at a time, whoever
// wakes them; on the WALL clock a serial chain may run on the waker's thread instead of a new task.
#include "executor_internal.h"

namespace pushflow::runtime::internal {
namespace {

// A serial node's run state: a wake-up moves kIdle -> kActive and starts a run; wake-ups during a run turn it into
// kRerun, so the run goes round once more instead of queueing another.
enum RunState : int { kIdle = 0, kActive = 1, kRerun = 2 };
constexpr int kMaxInlineDepth = 16;

// True when the caller must start a run.
bool claim(NodeRt& n) {
  int s = n.run_state.load(std::memory_order_acquire);
  for (;;) {
    if (s == kRerun) return false;
    if (n.run_state.compare_exchange_weak(s, s == kIdle ? kActive : kRerun, std::memory_order_acq_rel))
      return s == kIdle;
  }
}

// Ends a run; true when work arrived during it and the run must go round again.
bool release(NodeRt& n) {
  int expected = kActive;
  if (n.run_state.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) return false;
  n.run_state.store(kActive, std::memory_order_release);
  return true;
}

}  // namespace

void GraphRun::on_token(NodeRt& n, int64_t tick_ns) {
  if (n.is_source) run_source(n, tick_ns);
  else if (n.serial) run_serial(n);
  else drain(n);
  if (!sim) in_flight.fetch_sub(1, std::memory_order_acq_rel);
}

void GraphRun::put_token(NodeRt& n, int64_t tick_ns) {
  if (!sim) in_flight.fetch_add(1, std::memory_order_acq_rel);
  flow->put(n.index, tick_ns);
}

void GraphRun::run_serial(NodeRt& n) {
  do drain(n);
  while (release(n));
}

// `inline_ok`: the waker is this node's only producer in a serial chain, so the node may run right here on the
// waker's thread (WALL clock), as oneTBB's task bypass would, without a task per hop.
void GraphRun::wake(NodeRt& n, bool inline_ok) {
  if (n.is_source) return;  // sources sample their inputs at their own ticks
  if (!n.serial) {
    put_token(n, 0);
    return;
  }
  if (!claim(n)) return;
  thread_local int inline_depth = 0;
  if (inline_ok && inline_depth < kMaxInlineDepth) {
    ++inline_depth;
    run_serial(n);
    --inline_depth;
    return;
  }
  put_token(n, 0);
}

// Fires as long as the inputs align (and nothing downstream holds the node back).
void GraphRun::drain(NodeRt& n) {
  Firing local;
  Firing& f = n.serial ? n.firing_buffer : local;
  for (;;) {
    if (blocked_downstream(n)) return;  // woken again when the consumer makes room
    uint64_t firing;
    {
      std::lock_guard<std::mutex> lock(n.mu);
      if (sim && n.busy_until_ns > now()) return;  // woken when its charged compute is over
      const bool took = n.aligner->try_take(&f);
      refresh_full_flags(n);
      if (!took) return;
      firing = n.firings++;
    }
    fire(n, f, firing);
  }
}

void GraphRun::run_source(NodeRt& n, int64_t tick_ns) {
  Firing f;
  uint64_t firing;
  {
    std::lock_guard<std::mutex> lock(n.mu);
    n.aligner->take_latest(&f);
    firing = n.firings++;
    refresh_full_flags(n);
  }
  f.stamp_ns = tick_ns;
  f.lineage_ns = tick_ns;
  f.oldest_arrival_ns = now();
  f.oldest_arrival_wall_ns = wall_ns();
  schedule_next_tick(n, fire(n, f, firing));
}

}  // namespace pushflow::runtime::internal
