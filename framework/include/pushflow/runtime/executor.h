#pragma once
// Runs a validated graph on a oneTBB flow graph.
//
// Each node is a tbb::flow::function_node (concurrency = the node's max_concurrency). Edges are the executor's own
// bounded queues, one per connected input (oneTBB's buffers are unbounded and never drop), so that every edge has a
// capacity, an overflow policy and drop counters. A packet arriving in a queue wakes its consumer; the consumer's
// InputAligner decides, under the timestamp policies, whether it can fire.
//
// Clocks:
//   SIM  — virtual time, advanced from event to event (source ticks, delayed deliveries). Within one instant the
//          executor runs "delta cycles": outputs of one cycle are sorted (by producer, firing, order) and delivered
//          together before the next, so the same graph and seed give identical results on any number of threads.
//          Compute can be charged to virtual time per node (measured or fixed): the node is busy and its outputs
//          leave later, as on a robot.
//   WALL — real time; sources are ticked by a scheduler thread; outputs are delivered at once.
//
// Backpressure: a node whose output feeds a BLOCK queue at capacity does not fire (a source is not ticked) until the
// consumer makes room. A graph that can make no progress this way is reported as stalled, naming each full queue and
// what each waiting input needs.
//
// Shutdown: on duration, end of stream (no source will tick again and nothing is in flight), a node's
// request_stop(), or an interrupt. Queued work is drained, whatever remains is counted as left_at_shutdown, and
// every opened node is closed.

#include <pushflow/runtime/input_aligner.h>
#include <pushflow/runtime/profiler.h>
#include <pushflow/runtime/validator.h>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::runtime {

struct EdgeReport {
  std::string from;  // "node.port"
  std::string to;    // "node.port"
  std::string policy;
  std::string overflow;
  uint32_t capacity = 0;
  InputStats stats;
};

struct NodeReport {
  std::string name;
  std::string plugin;
  NodeProfile profile;
};

struct LatencyReport {
  std::string from, to;
  Histogram latency_ns;
};

// Why a run ended.
enum class EndReason {
  kNotRun,         // the graph did not run (a node failed to open)
  kDuration,       // graph time reached executor.duration_s
  kEndOfStream,    // no source will tick again and nothing is in flight
  kStopRequested,  // a node called request_stop(); RunReport::stop_request says which and why
  kInterrupted,    // RunOptions::interrupt was set
  kStalled,        // no node can make progress (a source held back by a full BLOCK queue); see stall_report
};
// "not_run", "duration", "end_of_stream", "stop_requested", "interrupted", "stalled".
const char* to_string(EndReason reason);

struct RunReport {
  std::string graph_path;
  std::string clock;
  int threads = 0;
  bool profiling = true;
  int64_t graph_time_ns = 0;  // how far the graph clock got
  int64_t wall_time_ns = 0;
  EndReason end_reason = EndReason::kNotRun;
  std::string stop_request;   // kStopRequested: "NODE: reason", the first node that asked
  std::string stall_report;   // what each waiting node needs, when stalled or when work was left
  std::vector<NodeReport> nodes;
  std::vector<EdgeReport> edges;
  std::vector<LatencyReport> latencies;
  std::vector<TraceEvent> trace;
  std::map<std::string, double> metrics;  // "node.name" -> mean of what the node recorded
  uint64_t node_errors() const;
  // The end reason for people: to_string(end_reason), or "stopped by NODE: reason".
  std::string end_text() const;
};

struct RunOptions {
  const std::atomic<bool>* interrupt = nullptr;  // set by a signal handler to stop the run
  bool keep_trace = false;
  // Called about twice a second with the fraction done (graph time / duration; -1 when unbounded).
  std::function<void(double fraction, int64_t graph_time_ns)> progress;
};

class Executor {
 public:
  explicit Executor(ResolvedGraph* graph);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Opens every node, runs to a stop condition, drains and closes. An error means the graph could not run (a node
  // failed to open) or stalled; node errors during the run are counted in the report instead.
  Status run(const RunOptions& options, RunReport* report);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushflow::runtime
