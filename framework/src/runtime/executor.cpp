#include <pushflow/runtime/executor.h>

#include <spdlog/spdlog.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <queue>
#include <sstream>
#include <thread>
#include <tuple>

namespace pushflow::runtime {
namespace {

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

uint64_t mix_seed(uint64_t seed, const std::string& name) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the name, then splitmix64 with the graph seed
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  uint64_t z = seed + h + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

struct Subscriber {
  int node;
  int input;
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

struct Tick {
  int64_t time_ns;
  int node;
  bool operator>(const Tick& o) const { return std::tie(time_ns, node) > std::tie(o.time_ns, o.node); }
};

template <class T>
using MinHeap = std::priority_queue<T, std::vector<T>, std::greater<T>>;

}  // namespace

class LifecycleContext;

struct Executor::Impl {
  struct NodeRt {
    int index = 0;
    ResolvedNode* spec = nullptr;
    bool is_source = false;
    std::mutex mu;
    std::unique_ptr<InputAligner> aligner;
    std::vector<std::vector<Subscriber>> subscribers;  // per output port
    std::vector<Subscriber> block_consumers;           // consumers fed through BLOCK queues
    std::unique_ptr<std::atomic<bool>[]> input_full;   // per input: BLOCK queue at capacity
    std::unique_ptr<tbb::flow::function_node<int64_t>> body;
    std::atomic<int> run_state{0};  // serial nodes: kIdle, kActive or kRerun
    int inline_successor = -1;      // WALL: the one consumer a serial chain runs on this thread
    // Reused from firing to firing by serial nodes (only one of their firings runs at a time).
    Firing firing_buffer;
    std::vector<Packet> output_buffer;
    std::vector<int> port_buffer;
    uint64_t firings = 0;
    int64_t busy_until_ns = 0;  // SIM: charged compute
    std::vector<int64_t> last_out_stamp;
    std::shared_ptr<spdlog::logger> log;
    uint64_t seed = 0;
    bool opened = false;
    bool source_done = false;
  };

  class FiringContext;

  ResolvedGraph* graph;
  bool sim = true;
  std::vector<std::unique_ptr<NodeRt>> nodes;
  std::unique_ptr<Profiler> profiler;
  std::unique_ptr<tbb::flow::graph> tbb_graph;

  // Clock.
  std::atomic<int64_t> sim_now{0};
  int64_t wall_start = 0;
  int64_t now() const { return sim ? sim_now.load(std::memory_order_relaxed) : wall_ns() - wall_start; }

  // Figures nodes record: "node.name" -> (sum, count).
  std::mutex metrics_mu;
  std::map<std::string, std::pair<double, int>> metrics;
  void record_metric(const std::string& node, const std::string& name, double value) {
    std::lock_guard<std::mutex> lock(metrics_mu);
    auto& m = metrics[node + "." + name];
    m.first += value;
    ++m.second;
  }

  // Stop requests from nodes.
  std::mutex stop_mu;
  std::string stop_reason;
  std::atomic<bool> stop_requested{false};

  // SIM: outputs of the current delta cycle, then the time-ordered queue of deliveries.
  std::mutex pending_mu;
  std::vector<Delivery> pending;
  MinHeap<Delivery> future;

  // Source ticks (both clocks).
  std::mutex tick_mu;
  std::condition_variable tick_cv;
  MinHeap<Tick> ticks;
  std::vector<Tick> parked;  // due, but held back by a full BLOCK queue
  std::atomic<int64_t> in_flight{0};  // WALL: tokens not yet finished

  explicit Impl(ResolvedGraph* g) : graph(g) {}
  // The oneTBB nodes must go before the graph they belong to.
  ~Impl() {
    for (auto& n : nodes) n->body.reset();
  }

  // ------------------------------------------------------------------------------------------------------------
  // Set-up.

  void build() {
    sim = graph->executor.clock() == graph::ExecutorOptions::SIM;
    const int n = static_cast<int>(graph->nodes.size());
    for (int i = 0; i < n; ++i) {
      auto rt = std::make_unique<NodeRt>();
      ResolvedNode& rn = graph->nodes[i];
      const NodeContract& c = rn.contract();
      rt->index = i;
      rt->spec = &rn;
      rt->is_source = c.is_source;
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
      const double rate = graph->nodes[i].max_rate_hz;
      rt->aligner = std::make_unique<InputAligner>(std::move(configs), rate > 0 ? static_cast<int64_t>(1e9 / rate) : 0);
      rt->input_full = std::make_unique<std::atomic<bool>[]>(c.inputs.size());
      for (size_t p = 0; p < c.inputs.size(); ++p) rt->input_full[p] = false;
      rt->subscribers.resize(c.outputs.size());
      rt->last_out_stamp.assign(c.outputs.size(), INT64_MIN);
      rt->log = spdlog::default_logger()->clone(rn.name);
      rt->seed = mix_seed(graph->executor.seed(), rn.name);
      nodes.push_back(std::move(rt));
    }
    for (int i = 0; i < n; ++i) {
      const ResolvedNode& rn = graph->nodes[i];
      for (size_t p = 0; p < rn.inputs.size(); ++p) {
        const ResolvedInput& ri = rn.inputs[p];
        if (!ri.connected) continue;
        nodes[ri.from_node]->subscribers[ri.from_port].push_back({i, static_cast<int>(p)});
        if (ri.spec.queue().overflow() == graph::Queue::BLOCK)
          nodes[ri.from_node]->block_consumers.push_back({i, static_cast<int>(p)});
      }
    }
    // Serial chains: a node with one connected output feeding one serial consumer whose only connected input it is.
    for (auto& rt : nodes) {
      int consumer = -1, count = 0;
      for (const auto& subs : rt->subscribers)
        for (const Subscriber& s : subs) {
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

  void build_tbb_nodes() {
    tbb_graph = std::make_unique<tbb::flow::graph>();
    for (auto& rt : nodes) {
      NodeRt* node = rt.get();
      const size_t concurrency = node->is_source ? 1 : static_cast<size_t>(node->spec->max_concurrency);
      node->body = std::make_unique<tbb::flow::function_node<int64_t>>(
          *tbb_graph, concurrency, [this, node](int64_t tick_ns) {
            if (node->is_source) run_source(*node, tick_ns);
            else if (node->spec->max_concurrency == 1) run_serial(*node);
            else drain(*node);
            if (!sim) in_flight.fetch_sub(1, std::memory_order_acq_rel);
            return tbb::flow::continue_msg();
          });
    }
  }

  bool keep_trace = false;

  // ------------------------------------------------------------------------------------------------------------
  // Firing.

  bool blocked_downstream(const NodeRt& n) const {
    for (const Subscriber& s : n.block_consumers)
      if (nodes[s.node]->input_full[s.input].load(std::memory_order_acquire)) return true;
    return false;
  }

  void put_token(NodeRt& n, int64_t tick_ns) {
    if (!sim) in_flight.fetch_add(1, std::memory_order_acq_rel);
    n.body->try_put(tick_ns);
  }

  // Serial nodes (max_concurrency 1) run one drain at a time: a wake-up moves kIdle -> kActive and starts a run;
  // wake-ups during a run turn it into kRerun, so the run goes round once more instead of queueing another.
  enum RunState : int { kIdle = 0, kActive = 1, kRerun = 2 };
  static constexpr int kMaxInlineDepth = 16;

  // True when the caller must start a run.
  static bool claim(NodeRt& n) {
    int s = n.run_state.load(std::memory_order_acquire);
    for (;;) {
      if (s == kRerun) return false;
      if (n.run_state.compare_exchange_weak(s, s == kIdle ? kActive : kRerun, std::memory_order_acq_rel))
        return s == kIdle;
    }
  }
  // Ends a run; true when work arrived during it and the run must go round again.
  static bool release(NodeRt& n) {
    int expected = kActive;
    if (n.run_state.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) return false;
    n.run_state.store(kActive, std::memory_order_release);
    return true;
  }

  void run_serial(NodeRt& n) {
    do drain(n);
    while (release(n));
  }

  // `inline_ok`: the waker is this node's only producer in a serial chain, so the node may run right here on the
  // waker's thread (WALL clock), as oneTBB's task bypass would, without a task per hop.
  void wake(NodeRt& n, bool inline_ok = false) {
    if (n.is_source) return;  // sources sample their inputs at their own ticks
    if (n.spec->max_concurrency > 1) {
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

  // Refreshes a node's BLOCK flags after its queues changed; wakes producers that may run again.
  void refresh_full_flags(NodeRt& n) {
    for (size_t p = 0; p < n.aligner->num_inputs(); ++p) {
      const bool full = n.aligner->blocked(static_cast<int>(p));
      const bool was = n.input_full[p].exchange(full, std::memory_order_acq_rel);
      if (was && !full) {
        NodeRt& producer = *nodes[n.spec->inputs[p].from_node];
        if (producer.is_source) tick_cv.notify_all();
        else wake(producer);
      }
    }
  }

  // `wall`: the wall clock now, as the caller already read it.
  void push_to(const Subscriber& s, const Packet& p, int64_t wall) {
    NodeRt& consumer = *nodes[s.node];
    const int64_t graph_time = sim ? sim_now.load(std::memory_order_relaxed) : wall - wall_start;
    std::lock_guard<std::mutex> lock(consumer.mu);
    consumer.aligner->push(s.input, p, graph_time, wall);
    if (consumer.aligner->blocked(s.input)) consumer.input_full[s.input].store(true, std::memory_order_release);
  }

  // Fires as long as the inputs align (and nothing downstream holds the node back).
  void drain(NodeRt& n) {
    Firing local;
    Firing& f = n.spec->max_concurrency == 1 ? n.firing_buffer : local;
    for (;;) {
      if (blocked_downstream(n)) return;  // woken again when the consumer makes room
      uint64_t firing;
      {
        std::lock_guard<std::mutex> lock(n.mu);
        if (sim && n.busy_until_ns > now()) return;  // woken when its charged compute is over
        if (!n.aligner->try_take(&f)) {
          refresh_full_flags(n);
          return;
        }
        firing = n.firings++;
        refresh_full_flags(n);
      }
      fire(n, f, firing);
    }
  }

  void run_source(NodeRt& n, int64_t tick_ns) {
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
    const std::optional<int64_t> next = fire(n, f, firing);
    std::lock_guard<std::mutex> lock(tick_mu);
    if (next) ticks.push({*next, n.index});
    else n.source_done = true;
    tick_cv.notify_all();
  }

  // Runs process() once; routes its outputs. Returns the next tick a source asked for.
  std::optional<int64_t> fire(NodeRt& n, const Firing& f, uint64_t firing);

  void deliver(NodeRt& producer, int port, const Packet& p, int64_t at_ns, int64_t wall, uint64_t firing, int order) {
    if (p.stamp_ns < producer.last_out_stamp[port]) {
      producer.log->warn("output '{}': timestamp {} ns is older than the previous {} ns; packet dropped",
                         producer.spec->contract().outputs[port].name, p.stamp_ns, producer.last_out_stamp[port]);
      return;
    }
    producer.last_out_stamp[port] = p.stamp_ns;
    if (profiler->tracks_lineage(producer.index)) profiler->record_emission(producer.index, p.lineage_ns, at_ns);
    if (sim) {
      std::lock_guard<std::mutex> lock(pending_mu);
      pending.push_back({at_ns, producer.index, firing, order, port, p});
      return;
    }
    for (const Subscriber& s : producer.subscribers[port]) {
      push_to(s, p, wall);
      wake(*nodes[s.node], s.node == producer.inline_successor);
    }
  }

  // ------------------------------------------------------------------------------------------------------------
  // Stop conditions and reports.

  void request_stop(const std::string& node, const std::string& reason) {
    std::lock_guard<std::mutex> lock(stop_mu);
    if (!stop_requested.exchange(true)) stop_reason = "stopped by " + node + ": " + reason;
    tick_cv.notify_all();
  }

  std::string describe_waiting() {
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

  // A node's stop request or an interrupt: sets the report's end reason and returns true.
  bool stop_condition(const RunOptions& options, RunReport* report) {
    if (stop_requested) {
      std::lock_guard<std::mutex> lock(stop_mu);
      report->end_reason = stop_reason;
      return true;
    }
    if (options.interrupt && options.interrupt->load()) {
      report->end_reason = "interrupted";
      return true;
    }
    return false;
  }

  LifecycleContext lifecycle_context(NodeRt& n, int64_t now_ns);
  Status open_all();
  void close_all();
  void run_sim(const RunOptions& options, RunReport* report);
  void run_wall(const RunOptions& options, RunReport* report);
  void fill_report(RunReport* report);

  // SIM helpers.
  void flush_pending();  // this cycle's outputs -> the time-ordered queue
  void deliver_due(int64_t t_ns);
  bool tick_sources_due(int64_t t_ns);
};

// ----------------------------------------------------------------------------------------------------------------

class Executor::Impl::FiringContext : public ProcessContext {
 public:
  FiringContext(Impl* ex, NodeRt* node, const Firing* firing, std::vector<Packet>* outputs, std::vector<int>* ports)
      : ex_(ex), node_(node), firing_(firing), outputs_(outputs), ports_(ports) {
    outputs_->clear();
    ports_->clear();
  }

  const std::string& node_name() const override { return node_->spec->name; }
  spdlog::logger& log() override { return *node_->log; }
  int64_t now_ns() const override { return ex_->now(); }
  uint64_t seed() const override { return node_->seed; }
  void request_stop(const std::string& reason) override { ex_->request_stop(node_->spec->name, reason); }
  void record_metric(const std::string& name, double value) override {
    ex_->record_metric(node_->spec->name, name, value);
  }
  int64_t stamp_ns() const override { return firing_->stamp_ns; }
  void schedule_tick(int64_t t_ns) override { next_tick_ = std::max(t_ns, ex_->now() + 1); }

  const std::optional<int64_t>& next_tick() const { return next_tick_; }

 protected:
  const ParamValue& param_value(int index) const override { return node_->spec->params[index]; }
  const Packet* input_packet(int index) const override {
    if (index < 0 || index >= static_cast<int>(firing_->inputs.size())) return nullptr;
    const Packet& p = firing_->inputs[index];
    return p.data ? &p : nullptr;
  }
  void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) override {
    PUSHFLOW_DEMAND(index >= 0 && index < static_cast<int>(node_->subscribers.size()));
    outputs_->push_back(Packet{stamp_ns, firing_->lineage_ns, std::move(data)});
    ports_->push_back(index);
  }

 private:
  Impl* ex_;
  NodeRt* node_;
  const Firing* firing_;
  std::vector<Packet>* outputs_;  // what process() emitted, in order, and on which port
  std::vector<int>* ports_;
  std::optional<int64_t> next_tick_;
};

// Context for open() and close().
class LifecycleContext : public Context {
 public:
  using MetricSink = std::function<void(const std::string&, double)>;
  LifecycleContext(const ResolvedNode& node, spdlog::logger& log, uint64_t seed, int64_t now_ns, MetricSink metrics)
      : node_(node), log_(log), seed_(seed), now_ns_(now_ns), metrics_(std::move(metrics)) {}
  const std::string& node_name() const override { return node_.name; }
  spdlog::logger& log() override { return log_; }
  int64_t now_ns() const override { return now_ns_; }
  uint64_t seed() const override { return seed_; }
  void request_stop(const std::string&) override {}
  void record_metric(const std::string& name, double value) override { metrics_(name, value); }

 protected:
  const ParamValue& param_value(int index) const override { return node_.params[index]; }

 private:
  const ResolvedNode& node_;
  spdlog::logger& log_;
  uint64_t seed_;
  int64_t now_ns_;
  MetricSink metrics_;
};

std::optional<int64_t> Executor::Impl::fire(NodeRt& n, const Firing& f, uint64_t firing) {
  std::vector<Packet> local_outputs;
  std::vector<int> local_ports;
  const bool serial = n.is_source || n.spec->max_concurrency == 1;
  std::vector<Packet>& outputs = serial ? n.output_buffer : local_outputs;
  std::vector<int>& ports = serial ? n.port_buffer : local_ports;
  FiringContext ctx(this, &n, &f, &outputs, &ports);
  const int64_t t0 = wall_ns();
  const int64_t fired_at = sim ? sim_now.load(std::memory_order_relaxed) : t0 - wall_start;
  Status status;
  try {
    status = n.spec->node->process(ctx);
  } catch (const std::exception& e) {
    status = Status::Error(std::string("exception escaped process(): ") + e.what());
  } catch (...) {
    status = Status::Error("unknown exception escaped process()");
  }
  const int64_t t1 = wall_ns();
  profiler->record_firing(n.index, t0, t1, fired_at - f.oldest_arrival_ns, f.oldest_arrival_wall_ns, !status.ok());
  if (!status.ok()) {
    n.log->error("process() failed at stamp {} ns: {}", f.stamp_ns, status.message());
  }

  int64_t leave_at = fired_at;
  if (sim && !n.is_source) {
    const graph::ComputeCharge& charge = n.spec->charge;
    int64_t charged = 0;
    if (charge.mode() == graph::ComputeCharge::MEASURED) charged = t1 - t0;
    if (charge.mode() == graph::ComputeCharge::FIXED) charged = static_cast<int64_t>(charge.fixed_ms() * 1e6);
    if (charged > 0) {
      leave_at = fired_at + charged;
      {
        std::lock_guard<std::mutex> lock(n.mu);
        n.busy_until_ns = leave_at;
      }
      std::lock_guard<std::mutex> lock(pending_mu);
      pending.push_back({leave_at, n.index, firing, -1, -1, Packet{}});  // wake when done
    }
  }
  for (size_t k = 0; k < outputs.size(); ++k) deliver(n, ports[k], outputs[k], leave_at, t1, firing, static_cast<int>(k));
  outputs.clear();  // release payloads now, not at the thread's next firing
  return ctx.next_tick();
}

// ----------------------------------------------------------------------------------------------------------------
// Lifecycle.

LifecycleContext Executor::Impl::lifecycle_context(NodeRt& n, int64_t now_ns) {
  return LifecycleContext(*n.spec, *n.log, n.seed, now_ns,
                          [this, &n](const std::string& k, double v) { record_metric(n.spec->name, k, v); });
}

Status Executor::Impl::open_all() {
  for (auto& n : nodes) {
    LifecycleContext ctx = lifecycle_context(*n, 0);
    Status s;
    try {
      s = n->spec->node->open(ctx);
    } catch (const std::exception& e) {
      s = Status::Error(std::string("exception escaped open(): ") + e.what());
    }
    if (!s.ok()) {
      close_all();
      return StatusBuilder() << n->spec->location.str() << ": node '" << n->spec->name << "' (plugin '"
                             << n->spec->plugin->name() << "') failed to open: " << s.message();
    }
    n->opened = true;
  }
  return Status::Ok();
}

void Executor::Impl::close_all() {
  for (auto& n : nodes) {
    if (!n->opened) continue;
    LifecycleContext ctx = lifecycle_context(*n, now());
    Status s;
    try {
      s = n->spec->node->close(ctx);
    } catch (const std::exception& e) {
      s = Status::Error(std::string("exception escaped close(): ") + e.what());
    }
    if (!s.ok()) n->log->error("close() failed: {}", s.message());
    n->opened = false;
  }
}

// ----------------------------------------------------------------------------------------------------------------
// SIM clock.

void Executor::Impl::flush_pending() {
  std::lock_guard<std::mutex> lock(pending_mu);
  for (Delivery& d : pending) future.push(std::move(d));
  pending.clear();
}

void Executor::Impl::deliver_due(int64_t t_ns) {
  flush_pending();
  std::vector<int> to_wake;
  while (!future.empty() && future.top().time_ns <= t_ns) {
    const Delivery d = future.top();
    future.pop();
    if (d.port < 0) {
      to_wake.push_back(d.producer);
      continue;
    }
    for (const Subscriber& s : nodes[d.producer]->subscribers[d.port]) {
      push_to(s, d.packet, wall_ns());
      to_wake.push_back(s.node);
    }
  }
  // Wake only after every packet of this cycle is queued, so firings never see a partial cycle.
  std::sort(to_wake.begin(), to_wake.end());
  to_wake.erase(std::unique(to_wake.begin(), to_wake.end()), to_wake.end());
  for (int i : to_wake) wake(*nodes[i]);
}

// Ticks the sources due at t (and parked ones that may run now). Returns true when any was ticked.
bool Executor::Impl::tick_sources_due(int64_t t_ns) {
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

void Executor::Impl::run_sim(const RunOptions& options, RunReport* report) {
  const int64_t duration_ns = static_cast<int64_t>(graph->executor.duration_s() * 1e9);
  for (auto& n : nodes)
    if (n->is_source) ticks.push({0, n->index});
  int64_t last_progress = wall_ns();
  auto next_event = [&]() -> std::optional<int64_t> {
    std::optional<int64_t> t;
    {
      std::lock_guard<std::mutex> lock(pending_mu);
      for (const Delivery& d : pending) t = std::min(t.value_or(d.time_ns), d.time_ns);
    }
    if (!future.empty()) t = std::min(t.value_or(future.top().time_ns), future.top().time_ns);
    std::lock_guard<std::mutex> lock(tick_mu);
    if (!ticks.empty()) t = std::min(t.value_or(ticks.top().time_ns), ticks.top().time_ns);
    return t;
  };

  for (;;) {
    if (stop_condition(options, report)) break;
    const std::optional<int64_t> t = next_event();
    if (!t) {
      std::lock_guard<std::mutex> lock(tick_mu);
      if (!parked.empty()) {
        report->end_reason = "stalled";
        report->stall_report = "no node can make progress: a source is held back by a full BLOCK queue\n";
      } else {
        report->end_reason = "end_of_stream";
      }
      break;
    }
    if (duration_ns > 0 && *t > duration_ns) {
      sim_now = duration_ns;
      report->end_reason = "duration";
      break;
    }
    sim_now = std::max(sim_now.load(), *t);
    const int64_t now_ns = sim_now;
    // One instant: source ticks, then delta cycles until nothing more happens at this time. The sources must all
    // have finished before the first delivery, so that everything they emit at this instant arrives in one cycle
    // (a consumer must never see one source's packet at t without another's at the same t).
    tick_sources_due(now_ns);
    tbb_graph->wait_for_all();
    deliver_due(now_ns);
    tbb_graph->wait_for_all();
    for (;;) {
      bool more = false;
      {
        std::lock_guard<std::mutex> lock(pending_mu);
        for (const Delivery& d : pending) more = more || d.time_ns <= now_ns;
      }
      more = more || (!future.empty() && future.top().time_ns <= now_ns);
      bool parked_now;
      {
        std::lock_guard<std::mutex> lock(tick_mu);
        parked_now = !parked.empty();
      }
      if (more) deliver_due(now_ns);
      const bool ticked = parked_now && tick_sources_due(now_ns);
      if (!more && !ticked) {
        flush_pending();
        break;
      }
      tbb_graph->wait_for_all();
    }
    if (options.progress && wall_ns() - last_progress > 500'000'000) {
      last_progress = wall_ns();
      options.progress(duration_ns > 0 ? static_cast<double>(now_ns) / static_cast<double>(duration_ns) : -1.0,
                       now_ns);
    }
  }

  // Drain: deliver what is already on its way (no more source ticks), bounded so a loop cannot spin forever.
  for (int cycles = 0; cycles < 100000; ++cycles) {
    flush_pending();
    if (future.empty()) break;
    const int64_t t = future.top().time_ns;
    if (duration_ns > 0 && t > duration_ns) break;
    sim_now = std::max(sim_now.load(), t);
    deliver_due(sim_now);
    tbb_graph->wait_for_all();
  }
}

// ----------------------------------------------------------------------------------------------------------------
// WALL clock.

void Executor::Impl::run_wall(const RunOptions& options, RunReport* report) {
  const int64_t duration_ns = static_cast<int64_t>(graph->executor.duration_s() * 1e9);
  const double stall_s = graph->executor.stall_timeout_s() > 0 ? graph->executor.stall_timeout_s() : 10.0;
  const int64_t stall_ns = static_cast<int64_t>(stall_s * 1e9);
  for (auto& n : nodes)
    if (n->is_source) ticks.push({0, n->index});
  int64_t last_progress = wall_ns();
  int64_t parked_since = -1;

  std::unique_lock<std::mutex> lock(tick_mu);
  for (;;) {
    if (stop_condition(options, report)) break;
    const int64_t t = now();
    if (duration_ns > 0 && t >= duration_ns) {
      report->end_reason = "duration";
      break;
    }
    // Tick everything due; park sources that are held back.
    std::vector<Tick> due;
    due.swap(parked);
    while (!ticks.empty() && ticks.top().time_ns <= t) {
      due.push_back(ticks.top());
      ticks.pop();
    }
    for (const Tick& tick : due) {
      NodeRt& n = *nodes[tick.node];
      if (blocked_downstream(n)) {
        parked.push_back(tick);
      } else {
        lock.unlock();
        put_token(n, t);
        lock.lock();
      }
    }
    if (parked.empty()) {
      parked_since = -1;
    } else if (parked_since < 0) {
      parked_since = t;
    } else if (t - parked_since > stall_ns && in_flight.load() == 0) {
      report->end_reason = "stalled";
      report->stall_report = "no progress for " + std::to_string(stall_s) + " s: a source is held back by a full BLOCK queue\n";
      break;
    }
    if (ticks.empty() && parked.empty() && in_flight.load() == 0) {
      bool all_done = true;
      for (auto& n : nodes) all_done = all_done && (!n->is_source || n->source_done);
      if (all_done) {
        report->end_reason = "end_of_stream";
        break;
      }
    }
    if (options.progress && wall_ns() - last_progress > 500'000'000) {
      last_progress = wall_ns();
      lock.unlock();
      options.progress(duration_ns > 0 ? static_cast<double>(t) / static_cast<double>(duration_ns) : -1.0, t);
      lock.lock();
    }
    // Sleep until the next tick (or a wake-up: a stop request, a source finished, a queue drained).
    int64_t wait_ns = 20'000'000;
    if (!parked.empty()) wait_ns = 1'000'000;
    if (!ticks.empty()) wait_ns = std::min(wait_ns, ticks.top().time_ns - t);
    if (wait_ns > 0) tick_cv.wait_for(lock, std::chrono::nanoseconds(wait_ns));
  }
}

// ----------------------------------------------------------------------------------------------------------------

void Executor::Impl::fill_report(RunReport* report) {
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

Executor::Executor(ResolvedGraph* graph) : impl_(std::make_unique<Impl>(graph)) {}
Executor::~Executor() = default;

Status Executor::run(const RunOptions& options, RunReport* report) {
  Impl& ex = *impl_;
  *report = RunReport();
  ex.keep_trace = options.keep_trace;
  ex.build();
  const int threads = ex.graph->executor.threads() > 0 ? ex.graph->executor.threads()
                                                       : static_cast<int>(std::thread::hardware_concurrency());
  report->threads = threads;
  PF_RETURN_IF_ERROR(ex.open_all());
  const int64_t wall0 = wall_ns();
  ex.wall_start = wall0;
  // SIM: the calling thread joins the arena and works during wait_for_all. WALL: it only schedules ticks, so the
  // arena's slots are all left to workers.
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads) + 1);
  tbb::task_arena arena(threads, ex.sim ? 1 : 0);
  arena.execute([&] {
    ex.build_tbb_nodes();
    if (ex.sim) ex.run_sim(options, report);
  });
  if (!ex.sim) ex.run_wall(options, report);
  arena.execute([&] { ex.tbb_graph->wait_for_all(); });
  report->wall_time_ns = wall_ns() - wall0;
  const std::string waiting = ex.describe_waiting();
  report->stall_report += waiting;
  for (auto& n : ex.nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    n->aligner->account_leftovers();
  }
  ex.close_all();
  ex.fill_report(report);
  if (report->end_reason == "stalled") {
    return StatusBuilder() << ex.graph->path << ": the graph stalled\n" << report->stall_report;
  }
  return Status::Ok();
}

uint64_t RunReport::node_errors() const {
  uint64_t n = 0;
  for (const auto& node : nodes) n += node.profile.errors;
  return n;
}

}  // namespace pushflow::runtime
