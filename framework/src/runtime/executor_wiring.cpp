// Wiring: the run-time state of every node, built from the resolved graph before anything runs. Each input gets its
// aligner queue, each output its subscribers; serial chains are found here for the WALL clock's inline runs.
#include "executor_internal.h"

namespace pushflow::runtime::internal {
namespace {

uint64_t mix_seed(uint64_t seed, const std::string& name) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the name, then splitmix64 with the graph seed
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  uint64_t z = seed + h + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::unique_ptr<InputAligner> make_aligner(const ResolvedNode& rn) {
  const NodeContract& c = rn.contract();
  std::vector<InputAligner::InputConfig> configs;
  for (size_t p = 0; p < c.inputs.size(); ++p) {
    InputAligner::InputConfig cfg;
    cfg.name = c.inputs[p].name;
    cfg.type = c.inputs[p].type;
    const ResolvedInput& ri = rn.inputs[p];
    cfg.connected = ri.connected;
    cfg.required = c.inputs[p].required;
    if (ri.connected) {
      cfg.policy = ri.spec.policy();
      cfg.tolerance_ns = ri.spec.tolerance_ns();
      cfg.interpolate = ri.spec.interpolate();
      cfg.capacity = ri.spec.queue().capacity();
      cfg.overflow = ri.spec.queue().overflow();
    }
    configs.push_back(std::move(cfg));
  }
  const double rate = rn.max_rate_hz;
  return std::make_unique<InputAligner>(std::move(configs), rate > 0 ? static_cast<int64_t>(1e9 / rate) : 0);
}

}  // namespace

void GraphRun::build(bool keep_trace) {
  sim = graph->executor.clock() == graph::ExecutorOptions::SIM;
  const int n = static_cast<int>(graph->nodes.size());
  for (int i = 0; i < n; ++i) {
    auto rt = std::make_unique<NodeRt>();
    ResolvedNode& rn = graph->nodes[i];
    const NodeContract& c = rn.contract();
    rt->index = i;
    rt->spec = &rn;
    rt->is_source = c.is_source;
    rt->serial = c.is_source || rn.max_concurrency == 1;
    rt->aligner = make_aligner(rn);
    rt->input_full = std::make_unique<std::atomic<bool>[]>(c.inputs.size());
    for (size_t p = 0; p < c.inputs.size(); ++p) rt->input_full[p] = false;
    rt->outputs = std::vector<OutputRt>(c.outputs.size());
    rt->log = spdlog::default_logger()->clone(rn.name);
    rt->seed = mix_seed(graph->executor.seed(), rn.name);
    nodes.push_back(std::move(rt));
  }
  for (int i = 0; i < n; ++i) {
    const ResolvedNode& rn = graph->nodes[i];
    for (size_t p = 0; p < rn.inputs.size(); ++p) {
      const ResolvedInput& ri = rn.inputs[p];
      if (!ri.connected) continue;
      nodes[ri.from_node]->outputs[ri.from_port].subscribers.push_back({i, static_cast<int>(p)});
      if (ri.spec.queue().overflow() == graph::Queue::BLOCK)
        nodes[ri.from_node]->block_consumers.push_back({i, static_cast<int>(p)});
    }
  }
  // Serial chains: a node with one connected output feeding one serial consumer whose only connected input it is.
  for (auto& rt : nodes) {
    int consumer = -1, count = 0;
    for (const auto& out : rt->outputs)
      for (const Subscriber& s : out.subscribers) {
        consumer = s.node;
        ++count;
      }
    if (count != 1 || nodes[consumer]->is_source || nodes[consumer]->spec->max_concurrency != 1) continue;
    int inputs = 0;
    for (const auto& in : nodes[consumer]->spec->inputs) inputs += in.connected;
    if (inputs == 1) rt->inline_successor = consumer;
  }
  std::vector<std::pair<int, int>> pairs;
  for (const auto& l : graph->profiler.latency())
    pairs.emplace_back(graph->node_index.at(l.from()), graph->node_index.at(l.to()));
  profiler = std::make_unique<Profiler>(n, pairs, !graph->profiler.disabled(), keep_trace,
                                        graph->profiler.max_trace_events());
}

void GraphRun::build_flow_graph() {
  std::vector<size_t> concurrency;
  for (const auto& n : nodes) concurrency.push_back(n->is_source ? 1 : static_cast<size_t>(n->spec->max_concurrency));
  flow = std::make_unique<TbbFlowGraph>(
      concurrency, [this](int node, int64_t tick_ns) { on_token(*nodes[node], tick_ns); });
}

}  // namespace pushflow::runtime::internal
