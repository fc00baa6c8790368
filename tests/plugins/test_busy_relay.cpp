// test_busy_relay (test double): passes a scalar through after spinning for a known time, so profiler figures can
// be checked against it. It can also throw, to test that the executor contains exceptions at the node boundary.
#include <pushflow/pushflow.h>

#include <chrono>
#include <stdexcept>

namespace pushflow {

class TestBusyRelay : public Node {
 public:
  TestBusyRelay() {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "the same value");
    busy_us_ = declare_param<double>("busy_us", 0.0, "time to spin per call", {0, 1e7});
    throw_at_ = declare_param<int64_t>("throw_at_value", -1, "throw when the value equals this", {-1, 1e12});
  }
  Status process(ProcessContext& ctx) override {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::nanoseconds(static_cast<int64_t>(ctx.param(busy_us_) * 1e3));
    while (std::chrono::steady_clock::now() < until) {
    }
    const msg::Scalar& s = *ctx.input(in_);
    if (ctx.param(throw_at_) >= 0 && s.value() == static_cast<double>(ctx.param(throw_at_)))
      throw std::runtime_error("test exception");
    ctx.emit(out_, s);
    return Status::Ok();
  }

 private:
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
  Param<double> busy_us_;
  Param<int64_t> throw_at_;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TestBusyRelay, "Test double: a relay that takes a known time")
