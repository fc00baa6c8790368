// scalar_source: emits a counter as msg::Scalar, at a rate or as fast as backpressure allows. Benchmark traffic
// and a stand-in sensor for trying graphs out.
#include <pushflow/pushflow.h>

namespace pushflow {

class ScalarSource : public Node {
 public:
  ScalarSource() {
    declare_source();
    out_ = declare_output<msg::Scalar>("out", "0, 1, 2, ... stamped with the graph clock");
    count_ = declare_param<int64_t>("count", 100, "number of values to emit; 0 = until the graph stops",
                                    {0, 1e12});
    rate_hz_ = declare_param<double>("rate_hz", 10.0, "ticks per second; 0 = tick again at once", {0, 1e9});
    burst_ = declare_param<int64_t>("burst", 1, "values emitted per tick (same timestamp)", {1, 1 << 20});
  }

  Status open(Context& ctx) override {
    count_limit_ = ctx.param(count_);
    const double rate = ctx.param(rate_hz_);
    period_ns_ = rate > 0 ? static_cast<int64_t>(1e9 / rate) : 0;
    burst_size_ = ctx.param(burst_);
    return Status::Ok();
  }

  Status process(ProcessContext& ctx) override {
    for (int64_t i = 0; i < burst_size_ && (count_limit_ == 0 || next_ < count_limit_); ++i) {
      msg::Scalar s;
      s.mutable_header()->set_stamp_ns(ctx.stamp_ns());
      s.set_value(static_cast<double>(next_++));
      ctx.emit(out_, std::move(s));
    }
    if (count_limit_ == 0 || next_ < count_limit_) ctx.schedule_tick(ctx.now_ns() + period_ns_);
    return Status::Ok();
  }

 private:
  OutputPort<msg::Scalar> out_;
  Param<int64_t> count_, burst_;
  Param<double> rate_hz_;
  int64_t count_limit_ = 0, period_ns_ = 0, burst_size_ = 1, next_ = 0;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::ScalarSource, "Emits a counter (msg::Scalar) at a rate: benchmark and test traffic")
