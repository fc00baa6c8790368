#pragma once
// FakeProcessContext: a test double for unit-testing a node without the executor. Parameters start at the contract's
// defaults; tests set inputs by port name, call open(), then fire() (or run_source() for a source), and read what
// the node emitted, recorded, asked for (ticks, stop), and what it logged.
//
//   MyNode node;
//   pushflow::testing::FakeProcessContext ctx(node);
//   ctx.set_param("gain", 2.0);  // also written into the node's bound options field, as the runtime does
//   ASSERT_TRUE(node.open(ctx).ok());
//   ctx.set_input("in", msg, /*stamp_ns=*/100);
//   ASSERT_TRUE(ctx.fire(node).ok());  // node.process(ctx), then the inputs count as seen (is_new)
//   auto out = ctx.outputs<msg::Scalar>("out");  // [(stamp_ns, const msg::Scalar*)]
//   const msg::Scalar* last = ctx.last_output<msg::Scalar>("out");  // or null

#include <pushflow/node.h>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::testing {

class FakeProcessContext : public ProcessContext {
 public:
  explicit FakeProcessContext(const NodeContract& contract, std::string name = "node_under_test")
      : contract_(contract),
        name_(std::move(name)),
        logger_(std::make_shared<spdlog::logger>(name_, std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text_))) {
    logger_->set_level(spdlog::level::debug);
    logger_->set_pattern("%l %v");
    for (const ParamSpec& p : contract.params) params_.push_back(p.default_value);
    inputs_.resize(contract.inputs.size());
    seen_.resize(contract.inputs.size());
  }
  // A context for `node` that also writes parameters into the node's bound fields (Node::bind_param).
  explicit FakeProcessContext(Node& node, std::string name = "node_under_test")
      : FakeProcessContext(node.contract(), std::move(name)) {
    node_ = &node;
    node.assign_params(params_);
  }

  // Replaces the value of a parameter. Unlike the runtime, the fake checks no range, choice or order, so that a
  // test can hand a node what a graph could not; but the value must have the declared type, and a range or
  // 2-vector two numbers (the bound fields hold nothing else), or it throws std::invalid_argument.
  void set_param(const std::string& name, ParamValue value) {
    const size_t index = index_of(contract_.params, name);
    const ParamSpec& spec = contract_.params[index];
    const bool pair = spec.type == ParamType::kRange || spec.type == ParamType::kVector2;
    const auto* numbers = std::get_if<std::vector<double>>(&value);
    if (value.index() != spec.default_value.index() || (pair && numbers->size() != 2))
      throw std::invalid_argument("parameter '" + name + "' (" + to_string(spec.type) + "): the value has another "
                                  "type or count");
    params_[index] = std::move(value);
    if (node_) node_->assign_param(static_cast<int>(index), params_[index]);
  }

  template <class T>
  void set_input(const std::string& port, T value, int64_t stamp_ns) {
    inputs_[index_of(contract_.inputs, port)] = Packet{stamp_ns, stamp_ns, std::make_shared<const T>(std::move(value))};
  }
  void clear_input(const std::string& port) { inputs_[index_of(contract_.inputs, port)] = Packet{}; }
  void clear_inputs() {
    for (Packet& p : inputs_) p = Packet{};
  }
  // The firing time (and the graph clock, which the fake keeps equal to it).
  void set_stamp_ns(int64_t t) { stamp_ns_ = t; }
  // The graph seed the node sees (ctx.seed(); 7 unless set).
  void set_seed(uint64_t seed) { seed_ = seed; }

  // Sources: plays the executor's ticking. The first call fires the node at time 0, then at each time it asks for
  // with schedule_tick (a time not after the current tick becomes 1 ns after it, as in the executor), moving the
  // clock (stamp_ns, now_ns) to every tick, up to and including until_ns. It returns Ok when the next tick lies
  // beyond until_ns, or early when the node asks to stop or schedules no further tick, and the error of the first
  // process() call that fails. Call it again with a later time to go on; inputs set in between are what the node
  // reads (as "latest arrived") from its next tick on.
  //
  //   ctx.set_input("cmd_vel", command, /*stamp_ns=*/0);
  //   ASSERT_TRUE(ctx.run_source(node, /*until_ns=*/1'000'000'000).ok());
  Status run_source(Node& node, int64_t until_ns) {
    if (!source_started_) {
      source_started_ = true;
      next_tick_ = 0;
    }
    while (next_tick_ && *next_tick_ <= until_ns && !stop_reason_) {
      stamp_ns_ = *next_tick_;
      next_tick_.reset();
      Status status = fire(node);
      if (!status.ok()) return status;
      if (next_tick_ && *next_tick_ <= stamp_ns_) next_tick_ = stamp_ns_ + 1;
    }
    return Status::Ok();
  }

  // One firing: node.process(*this), after which the inputs count as seen by it: is_new() is false for an input
  // until set_input() gives it another packet, as for a held sample in the executor. (A test may call
  // node.process(ctx) itself, but then no firing is counted and every packet stays new.)
  Status fire(Node& node) {
    Status status = node.process(*this);
    seen_ = inputs_;
    return status;
  }

  // What the node emitted on one output port, in order: (stamp_ns, payload).
  template <class T>
  std::vector<std::pair<int64_t, const T*>> outputs(const std::string& port) const {
    const int index = static_cast<int>(index_of(contract_.outputs, port));
    std::vector<std::pair<int64_t, const T*>> found;
    for (const auto& e : emitted_)
      if (e.first == index) found.emplace_back(e.second.stamp_ns, static_cast<const T*>(e.second.data.get()));
    return found;
  }
  // The last payload emitted on one output port (since clear_outputs()), or null when there was none.
  template <class T>
  const T* last_output(const std::string& port) const {
    const int index = static_cast<int>(index_of(contract_.outputs, port));
    for (auto it = emitted_.rbegin(); it != emitted_.rend(); ++it)
      if (it->first == index) return static_cast<const T*>(it->second.data.get());
    return nullptr;
  }
  void clear_outputs() { emitted_.clear(); }

  const std::map<std::string, double>& metrics() const { return metrics_; }
  // Everything the node logged, one "level message" line each (debug and up).
  std::string log_text() const { return log_text_.str(); }
  const std::optional<std::string>& stop_reason() const { return stop_reason_; }
  const std::optional<int64_t>& next_tick_ns() const { return next_tick_; }

  // Context / ProcessContext.
  const std::string& node_name() const override { return name_; }
  spdlog::logger& log() override { return *logger_; }
  int64_t now_ns() const override { return stamp_ns_; }
  uint64_t seed() const override { return seed_; }
  void request_stop(const std::string& reason) override { stop_reason_ = reason; }
  void record_metric(const std::string& name, double value) override { metrics_[name] = value; }
  int64_t stamp_ns() const override { return stamp_ns_; }
  void schedule_tick(int64_t t_ns) override { next_tick_ = t_ns; }

 protected:
  const Packet* input_packet(int index) const override {
    const Packet& p = inputs_[static_cast<size_t>(index)];
    return p.data ? &p : nullptr;
  }
  bool input_is_new(int index) const override {
    const Packet& p = inputs_[static_cast<size_t>(index)];
    const Packet& seen = seen_[static_cast<size_t>(index)];
    return p.data && (p.data != seen.data || p.stamp_ns != seen.stamp_ns);
  }
  void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) override {
    emitted_.emplace_back(index, Packet{stamp_ns, stamp_ns, std::move(data)});
  }

 private:
  template <class Spec>
  static size_t index_of(const std::vector<Spec>& specs, const std::string& name) {
    for (size_t i = 0; i < specs.size(); ++i)
      if (specs[i].name == name) return i;
    throw std::invalid_argument("the node declares no '" + name + "'");
  }

  NodeContract contract_;
  Node* node_ = nullptr;  // set by the Node constructor: parameters are written into its bound fields
  std::string name_;
  std::ostringstream log_text_;  // before logger_, which writes into it
  std::shared_ptr<spdlog::logger> logger_;
  std::vector<ParamValue> params_;
  std::vector<Packet> inputs_;
  std::vector<Packet> seen_;  // the inputs of the last fire(), which keep their payloads' addresses taken
  std::vector<std::pair<int, Packet>> emitted_;
  std::map<std::string, double> metrics_;
  std::optional<std::string> stop_reason_;
  std::optional<int64_t> next_tick_;
  int64_t stamp_ns_ = 0;
  uint64_t seed_ = 7;
  bool source_started_ = false;  // run_source has fired the first tick
};

}  // namespace pushflow::testing
