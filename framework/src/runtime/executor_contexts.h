#pragma once
// The contexts a node sees: LifecycleContext in open() and close(), FiringContext in process(). Both read the
// node's name, logger and seed from its NodeRt and send recorded figures to the executor.

#include "executor_internal.h"

namespace pushflow::runtime::internal {

// What every context of one node shares. `Base` is Context or ProcessContext.
template <class Base>
class NodeContext : public Base {
 public:
  NodeContext(GraphRun* ex, NodeRt* node) : ex_(ex), node_(node) {}
  const std::string& node_name() const override { return node_->spec->name; }
  spdlog::logger& log() override { return *node_->log; }
  uint64_t seed() const override { return node_->seed; }
  void record_metric(const std::string& name, double value) override {
    ex_->record_metric(node_->spec->name, name, value);
  }
  GraphFigures graph_figures() const override { return ex_->figures(); }

 protected:
  GraphRun* ex_;
  NodeRt* node_;
};

// open() and close(): the clock stands at `now_ns`; a stop request is ignored (nothing runs yet, or any more).
class LifecycleContext final : public NodeContext<Context> {
 public:
  LifecycleContext(GraphRun* ex, NodeRt* node, int64_t now_ns) : NodeContext(ex, node), now_ns_(now_ns) {}
  int64_t now_ns() const override { return now_ns_; }
  void request_stop(const std::string&) override {}

 private:
  int64_t now_ns_;
};

// One process() call. Inputs come from `firing`; outputs are collected, in order, into `outputs` and `ports` (both
// cleared here and owned by the caller), for the executor to route once process() has returned.
class FiringContext final : public NodeContext<ProcessContext> {
 public:
  FiringContext(GraphRun* ex, NodeRt* node, const Firing* firing, std::vector<Packet>* outputs,
                std::vector<int>* ports);

  int64_t now_ns() const override { return ex_->now(); }
  void request_stop(const std::string& reason) override { ex_->request_stop(node_->spec->name, reason); }
  int64_t stamp_ns() const override { return firing_->stamp_ns; }
  void schedule_tick(int64_t t_ns) override;

  // The tick a source asked for, if any.
  const std::optional<int64_t>& next_tick() const { return next_tick_; }

 protected:
  const Packet* input_packet(int index) const override;
  bool input_is_new(int index) const override;
  void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) override;

 private:
  const Firing* firing_;
  std::vector<Packet>* outputs_;
  std::vector<int>* ports_;
  std::optional<int64_t> next_tick_;
};

}  // namespace pushflow::runtime::internal
