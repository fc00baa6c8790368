// test_busy_relay (test double): passes a scalar through after spinning for a known time, so profiler figures can
// be checked against it. It can also throw, to test that the executor contains exceptions at the node boundary.
#include <pushflow/pushflow.h>

#include <chrono>
#include <stdexcept>

namespace pushflow {

class TestBusyRelay : public Node {
 public:
  struct Options {
    double busy_us = 0.0;         // time to spin per call, us
    int64_t throw_at_value = -1;  // throw when the value equals this; -1 = never
  };

  TestBusyRelay() {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "the same value");
    bind_param("busy_us", &options_.busy_us, "time to spin per call", {0, 1e7});
    bind_param("throw_at_value", &options_.throw_at_value, "throw when the value equals this", {-1, 1e12});
  }
  Status process(ProcessContext& ctx) override {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::nanoseconds(static_cast<int64_t>(options_.busy_us * 1e3));
    while (std::chrono::steady_clock::now() < until) {
    }
    const msg::Scalar& s = *ctx.input(in_);
    if (options_.throw_at_value >= 0 && s.value() == static_cast<double>(options_.throw_at_value))
      throw std::runtime_error("test exception");
    ctx.emit(out_, s);
    return Status::Ok();
  }

 private:
  Options options_;
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TestBusyRelay, "Test double: a relay that takes a known time")
