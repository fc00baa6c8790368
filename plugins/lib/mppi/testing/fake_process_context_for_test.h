#pragma once
// Test double for node tests: a ProcessContext without an executor. Parameters start at the contract's defaults,
// inputs are set by port name, and emitted packets are kept for inspection.

#include <pushflow/node.h>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushflow::testing {

class FakeProcessContextForTest : public ProcessContext {
 public:
  struct Emitted {
    int port;
    int64_t stamp_ns;
    std::shared_ptr<const void> data;
  };

  explicit FakeProcessContextForTest(const NodeContract& contract)
      : contract_(contract), logger_(std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>())) {
    for (const ParamSpec& p : contract.params) params_.push_back(p.default_value);
    inputs_.resize(contract.inputs.size());
  }

  void set_param(const std::string& name, ParamValue value) {
    const ParamSpec* spec = contract_.find_param(name);
    if (!spec) throw std::invalid_argument("no parameter " + name);
    params_[static_cast<size_t>(spec - contract_.params.data())] = std::move(value);
  }
  template <class T>
  void set_input(const std::string& port, T value, int64_t stamp_ns) {
    const PortSpec* spec = contract_.find_input(port);
    if (!spec) throw std::invalid_argument("no input " + port);
    Packet& p = inputs_[static_cast<size_t>(spec - contract_.inputs.data())];
    p = Packet{stamp_ns, stamp_ns, std::make_shared<const T>(std::move(value))};
    has_input_.resize(inputs_.size(), false);
    has_input_[static_cast<size_t>(spec - contract_.inputs.data())] = true;
  }
  void set_stamp_ns(int64_t t) { stamp_ns_ = t; }

  // Emitted packets of one output port, in order.
  template <class T>
  std::vector<std::pair<int64_t, const T*>> outputs(const std::string& port) const {
    const PortSpec* spec = contract_.find_output(port);
    if (!spec) throw std::invalid_argument("no output " + port);
    std::vector<std::pair<int64_t, const T*>> found;
    for (const Emitted& e : emitted_) {
      if (e.port == static_cast<int>(spec - contract_.outputs.data()))
        found.emplace_back(e.stamp_ns, static_cast<const T*>(e.data.get()));
    }
    return found;
  }
  void clear_outputs() { emitted_.clear(); }

  const std::string& node_name() const override { return name_; }
  spdlog::logger& log() override { return *logger_; }
  int64_t now_ns() const override { return stamp_ns_; }
  uint64_t seed() const override { return 7; }
  void request_stop(const std::string&) override {}
  int64_t stamp_ns() const override { return stamp_ns_; }
  void schedule_tick(int64_t) override {}

 protected:
  const ParamValue& param_value(int index) const override { return params_[static_cast<size_t>(index)]; }
  const Packet* input_packet(int index) const override {
    const size_t i = static_cast<size_t>(index);
    return i < has_input_.size() && has_input_[i] ? &inputs_[i] : nullptr;
  }
  void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) override {
    emitted_.push_back({index, stamp_ns, std::move(data)});
  }

 private:
  NodeContract contract_;
  std::string name_ = "node_under_test";
  std::shared_ptr<spdlog::logger> logger_;
  std::vector<ParamValue> params_;
  std::vector<Packet> inputs_;
  std::vector<bool> has_input_;
  std::vector<Emitted> emitted_;
  int64_t stamp_ns_ = 0;
};

}  // namespace pushflow::testing
