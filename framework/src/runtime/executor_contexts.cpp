// The contexts a node sees, and the figures nodes record through them.
#include "executor_contexts.h"

#include <algorithm>

namespace pushflow::runtime::internal {

void GraphRun::record_metric(const std::string& node, const std::string& name, double value) {
  std::lock_guard<std::mutex> lock(metrics_mu);
  auto& m = metrics[node + "." + name];
  m.first += value;
  ++m.second;
}

GraphFigures GraphRun::figures() const {
  GraphFigures f;
  for (const auto& n : nodes) {
    const Profiler::Summary s = profiler->node_summary(n->index);
    f.nodes.push_back({n->spec->name, s.count, s.errors, static_cast<double>(s.p50_ns) * 1e-6,
                       static_cast<double>(s.p99_ns) * 1e-6});
  }
  for (const auto& [pair, s] : profiler->latency_summaries())
    f.latencies.push_back({nodes[pair.first]->spec->name, nodes[pair.second]->spec->name, s.count,
                           static_cast<double>(s.p50_ns) * 1e-6, static_cast<double>(s.p99_ns) * 1e-6});
  std::lock_guard<std::mutex> lock(metrics_mu);
  for (const auto& [name, sum_count] : metrics) f.metrics[name] = sum_count.first / sum_count.second;
  return f;
}

FiringContext::FiringContext(GraphRun* ex, NodeRt* node, const Firing* firing, std::vector<Packet>* outputs,
                             std::vector<int>* ports)
    : NodeContext(ex, node), firing_(firing), outputs_(outputs), ports_(ports) {
  outputs_->clear();
  ports_->clear();
}

void FiringContext::schedule_tick(int64_t t_ns) { next_tick_ = std::max(t_ns, ex_->now() + 1); }

const Packet* FiringContext::input_packet(int index) const {
  if (index < 0 || index >= static_cast<int>(firing_->inputs.size())) return nullptr;
  const Packet& p = firing_->inputs[index];
  return p.data ? &p : nullptr;
}

bool FiringContext::input_is_new(int index) const {
  return index >= 0 && index < static_cast<int>(firing_->is_new.size()) && firing_->is_new[index];
}

void FiringContext::emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) {
  PUSHFLOW_DEMAND(index >= 0 && index < static_cast<int>(node_->outputs.size()));
  outputs_->push_back(Packet{stamp_ns, firing_->lineage_ns, std::move(data)});
  ports_->push_back(index);
}

}  // namespace pushflow::runtime::internal
