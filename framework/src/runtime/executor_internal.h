#pragma once
// Private to the executor: the run-time state of one graph run (GraphRun) and of each of its nodes (NodeRt).
//
// GraphRun is one object because its parts call one another in a cycle (a firing delivers, a delivery wakes, a wake
// fires), but each part has its own file and owns the fields listed under it here:
//
//   executor.cpp             the public facade: Executor::run puts the steps below in order
//   executor_wiring.cpp      NodeRt per node from the resolved graph: aligners, subscribers, serial chains, seeds
//   executor_tbb.{h,cpp}     the oneTBB flow graph and task arena, hidden behind two small classes
//   executor_scheduling.cpp  tokens, serial run states (one drain at a time), draining aligned inputs, source firings
//   executor_delivery.cpp    outputs to consumers' queues: stamp order, BLOCK backpressure flags, wake-ups
//   executor_contexts.{h,cpp} the Context a node sees in open/close and in process
//   executor_invocation.cpp  one process() call: guarded, timed, charged to the SIM clock, outputs routed
//   executor_guarded_call.h  the one guard around open(), process() and close()
//   executor_lifecycle.cpp   open every node, close every opened node
//   executor_ticks.cpp       what both loops share: the source tick schedule, parking, progress callbacks
//   executor_sim_loop.cpp    the SIM clock: instants, delta cycles, the drain after the end
//   executor_wall_loop.cpp   the WALL clock: ticking in real time, stall detection
//   executor_report.cpp      stop requests and conditions, the end of a run and its report

#include <pushflow/runtime/executor.h>

#include "executor_tbb.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <string>
#include <tuple>
#include <vector>

namespace pushflow::runtime::internal {

// The steady clock, nanoseconds.
inline int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// One connected input of a node: where a packet goes.
struct Subscriber {
  int node;
  int input;
};

// One output port of a node. Stamps must not decrease per port; the executor enforces it here, for any concurrency.
struct OutputRt {
  std::vector<Subscriber> subscribers;
  std::atomic<int64_t> last_stamp_ns{INT64_MIN};
  std::atomic<bool> warned_stamp_decreased{false};  // the warning is logged once per port
};

// The run-time state of one node.
struct NodeRt {
  // Fixed once wired (executor_wiring.cpp).
  int index = 0;
  ResolvedNode* spec = nullptr;
  bool is_source = false;
  bool serial = false;  // max_concurrency 1: one firing at a time (sources are always serial)
  std::vector<OutputRt> outputs;           // per output port
  std::vector<Subscriber> block_consumers;  // consumers fed through BLOCK queues
  int inline_successor = -1;                // WALL: the one consumer a serial chain runs on this thread
  std::shared_ptr<spdlog::logger> log;
  uint64_t seed = 0;

  // Guarded by `mu`.
  std::mutex mu;
  std::unique_ptr<InputAligner> aligner;
  uint64_t firings = 0;
  int64_t busy_until_ns = 0;  // SIM: charged compute

  // Backpressure: per input, its BLOCK queue is at capacity (read by producers without `mu`).
  std::unique_ptr<std::atomic<bool>[]> input_full;

  // Serial scheduling: kIdle, kActive or kRerun (executor_scheduling.cpp). The buffers are reused from firing to
  // firing by serial nodes, which run one firing at a time.
  std::atomic<int> run_state{0};
  Firing firing_buffer;
  std::vector<Packet> output_buffer;
  std::vector<int> port_buffer;

  bool opened = false;       // only the thread in Executor::run touches it
  bool source_done = false;  // guarded by Impl::tick_mu
};

// A packet on its way, on the SIM clock: delivered at `time_ns` in (producer, firing, order) order.
struct Delivery {
  int64_t time_ns;
  int producer;
  uint64_t firing;
  int order;
  int port;  // -1: no packet, just wake `producer` (its charged compute is over)
  Packet packet;
  bool operator>(const Delivery& o) const {
    return std::tie(time_ns, producer, firing, order) > std::tie(o.time_ns, o.producer, o.firing, o.order);
  }
};

// A source due to fire at `time_ns`.
struct Tick {
  int64_t time_ns;
  int node;
  bool operator>(const Tick& o) const { return std::tie(time_ns, node) > std::tie(o.time_ns, o.node); }
};

// Calls RunOptions::progress at most twice a second of wall time, with the fraction of the duration done.
class ProgressThrottle {
 public:
  ProgressThrottle(const RunOptions& options, int64_t duration_ns)
      : options_(options), duration_ns_(duration_ns), last_wall_ns_(wall_ns()) {}
  void update(int64_t graph_time_ns);

 private:
  const RunOptions& options_;
  int64_t duration_ns_;
  int64_t last_wall_ns_;
};

template <class T>
using MinHeap = std::priority_queue<T, std::vector<T>, std::greater<T>>;

// One run of a graph: everything Executor::run needs between its steps. (Executor::Impl is this, under the name
// the public header gives it.)
struct GraphRun {
  explicit GraphRun(ResolvedGraph* g) : graph(g) {}

  // --- Wiring (executor_wiring.cpp) -------------------------------------------------------------------------------
  ResolvedGraph* graph;
  bool sim = true;
  std::vector<std::unique_ptr<NodeRt>> nodes;
  std::unique_ptr<Profiler> profiler;
  void build(bool keep_trace);

  // --- The flow graph (executor_tbb.cpp), built by executor_wiring.cpp inside the run's arena ---------------------
  std::unique_ptr<TbbFlowGraph> flow;
  void build_flow_graph();

  // --- Clock ------------------------------------------------------------------------------------------------------
  std::atomic<int64_t> sim_now{0};
  int64_t wall_start = 0;
  int64_t now() const { return sim ? sim_now.load(std::memory_order_relaxed) : wall_ns() - wall_start; }
  int64_t duration_ns() const { return static_cast<int64_t>(graph->executor.duration_s() * 1e9); }

  // --- Serial scheduling and draining (executor_scheduling.cpp) ---------------------------------------------------
  std::atomic<int64_t> in_flight{0};  // WALL: tokens not yet finished
  void on_token(NodeRt& n, int64_t tick_ns);  // the body of every flow-graph node
  void put_token(NodeRt& n, int64_t tick_ns);
  void wake(NodeRt& n, bool inline_ok = false);
  void run_serial(NodeRt& n);
  void drain(NodeRt& n);
  void run_source(NodeRt& n, int64_t tick_ns);

  // --- Delivery and backpressure (executor_delivery.cpp) ----------------------------------------------------------
  bool blocked_downstream(const NodeRt& n) const;
  void refresh_full_flags(NodeRt& n);
  void push_to(const Subscriber& s, const Packet& p, int64_t wall);
  bool admit_stamp(NodeRt& producer, int port, const Packet& p);
  void deliver(NodeRt& producer, int port, const Packet& p, int64_t at_ns, int64_t wall, uint64_t firing, int order);

  // --- Invocation contexts (executor_contexts.cpp): figures nodes record, "node.name" -> (sum, count) -------------
  mutable std::mutex metrics_mu;
  std::map<std::string, std::pair<double, int>> metrics;
  void record_metric(const std::string& node, const std::string& name, double value);
  GraphFigures figures() const;

  // --- One process() call (executor_invocation.cpp) ---------------------------------------------------------------
  std::optional<int64_t> fire(NodeRt& n, const Firing& f, uint64_t firing);

  // --- Lifecycle (executor_lifecycle.cpp) -------------------------------------------------------------------------
  Status open_all();
  void close_all();

  // --- Source ticks, shared by both loops (executor_ticks.cpp) ----------------------------------------------------
  std::mutex tick_mu;
  std::condition_variable tick_cv;
  MinHeap<Tick> ticks;
  std::vector<Tick> parked;  // due, but held back by a full BLOCK queue
  void schedule_first_ticks();
  void schedule_next_tick(NodeRt& source, const std::optional<int64_t>& next);
  bool tick_sources_due(int64_t t_ns);
  bool any_parked();

  // --- SIM clock (executor_sim_loop.cpp): outputs of the current delta cycle, then the time-ordered queue ---------
  std::mutex pending_mu;
  std::vector<Delivery> pending;
  MinHeap<Delivery> future;
  void run_sim(const RunOptions& options, RunReport* report);
  void run_instant(int64_t now_ns);
  std::optional<int64_t> next_sim_event();
  void flush_pending();  // this cycle's outputs -> the time-ordered queue
  void deliver_due(int64_t t_ns);

  // --- WALL clock (executor_wall_loop.cpp) ------------------------------------------------------------------------
  void run_wall(const RunOptions& options, RunReport* report);

  // --- Stop and report (executor_report.cpp) ----------------------------------------------------------------------
  std::mutex stop_mu;
  std::string stop_request;  // "NODE: reason" of the first request
  std::atomic<bool> stop_requested{false};
  void request_stop(const std::string& node, const std::string& reason);
  bool stop_condition(const RunOptions& options, RunReport* report);
  std::string describe_waiting();
  Status finish(int64_t wall0_ns, RunReport* report);
  void fill_report(RunReport* report);
};

}  // namespace pushflow::runtime::internal
