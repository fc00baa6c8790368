// Stopping and reporting: stop requests from nodes, the conditions the loops check, and the end of a run (work left
// in queues is counted, nodes are closed, the report is filled in).
#include "executor_internal.h"

#include <sstream>

namespace pushflow::runtime {

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::kNotRun: return "not_run";
    case EndReason::kDuration: return "duration";
    case EndReason::kEndOfStream: return "end_of_stream";
    case EndReason::kStopRequested: return "stop_requested";
    case EndReason::kInterrupted: return "interrupted";
    case EndReason::kStalled: return "stalled";
  }
  return "?";
}

uint64_t RunReport::node_errors() const {
  uint64_t n = 0;
  for (const auto& node : nodes) n += node.profile.errors;
  return n;
}

std::string RunReport::end_text() const {
  return end_reason == EndReason::kStopRequested ? "stopped by " + stop_request : to_string(end_reason);
}

namespace internal {

void GraphRun::request_stop(const std::string& node, const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(stop_mu);
    if (!stop_requested.load(std::memory_order_relaxed)) stop_request = node + ": " + reason;
    stop_requested.store(true, std::memory_order_release);
  }
  std::lock_guard<std::mutex> lock(tick_mu);
  tick_cv.notify_all();
}

// A node's stop request or an interrupt: sets the report's end reason and returns true.
bool GraphRun::stop_condition(const RunOptions& options, RunReport* report) {
  if (stop_requested.load(std::memory_order_acquire)) {
    std::lock_guard<std::mutex> lock(stop_mu);
    report->end_reason = EndReason::kStopRequested;
    report->stop_request = stop_request;
    return true;
  }
  if (options.interrupt && options.interrupt->load()) {
    report->end_reason = EndReason::kInterrupted;
    return true;
  }
  return false;
}

std::string GraphRun::describe_waiting() {
  std::ostringstream s;
  for (auto& n : nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    const bool blocked = blocked_downstream(*n);
    if (n->aligner->queued() == 0 && !blocked) continue;
    s << "  node '" << n->spec->name << "': " << n->aligner->describe_waiting();
    if (blocked) s << "held back by a full BLOCK queue downstream";
    s << "\n";
  }
  return s.str();
}

// After the loop and once every token has run: accounts for what is left, closes the nodes, fills the report.
// Returns an error when the graph stalled.
Status GraphRun::finish(int64_t wall0_ns, RunReport* report) {
  report->wall_time_ns = wall_ns() - wall0_ns;
  report->stall_report += describe_waiting();
  for (auto& n : nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    n->aligner->account_leftovers();
  }
  close_all();
  fill_report(report);
  if (report->end_reason == EndReason::kStalled)
    return StatusBuilder() << graph->path << ": the graph stalled\n" << report->stall_report;
  return Status::Ok();
}

void GraphRun::fill_report(RunReport* report) {
  report->graph_path = graph->path;
  report->clock = sim ? "SIM" : "WALL";
  report->profiling = profiler->enabled();
  report->graph_time_ns = now();
  for (auto& n : nodes) {
    report->nodes.push_back({n->spec->name, n->spec->plugin->name(), profiler->node(n->index)});
    const NodeContract& c = n->spec->contract();
    for (size_t p = 0; p < c.inputs.size(); ++p) {
      const ResolvedInput& ri = n->spec->inputs[p];
      if (!ri.connected) continue;
      const ResolvedNode& from = graph->nodes[ri.from_node];
      EdgeReport e;
      e.from = from.name + "." + from.contract().outputs[ri.from_port].name;
      e.to = n->spec->name + "." + c.inputs[p].name;
      e.policy = graph::Policy_Name(ri.spec.policy());
      e.overflow = graph::Queue::Overflow_Name(ri.spec.queue().overflow());
      e.capacity = ri.spec.queue().capacity();
      e.stats = n->aligner->stats(static_cast<int>(p));
      report->edges.push_back(std::move(e));
    }
  }
  for (const auto& l : profiler->latencies())
    report->latencies.push_back({graph->nodes[l.from].name, graph->nodes[l.to].name, l.latency_ns});
  report->trace = profiler->trace();
  for (const auto& [name, sum_count] : metrics) report->metrics[name] = sum_count.first / sum_count.second;
}

}  // namespace internal
}  // namespace pushflow::runtime
