#include "scalar_source_node.h"

namespace pushflow::scalar_source {

ScalarSourceNode::ScalarSourceNode() {
  declare_source();
  out_ = declare_output<msg::Scalar>("out", "0, 1, 2, ... stamped with the graph clock");
  bind_param("count", &options_.count, "number of values to emit; 0 = until the graph stops", {0, 1e12});
  bind_param("rate_hz", &options_.rate_hz, "ticks per second; 0 = tick again at once", {0, 1e9});
  bind_param("burst", &options_.burst, "values emitted per tick (same timestamp)", {1, 1 << 20});
}

Status ScalarSourceNode::open(Context&) {
  period_ns_ = options_.rate_hz > 0 ? static_cast<int64_t>(1e9 / options_.rate_hz) : 0;
  next_ = 0;
  return Status::Ok();
}

Status ScalarSourceNode::process(ProcessContext& ctx) {
  const int64_t count = options_.count;
  for (int64_t i = 0; i < options_.burst && (count == 0 || next_ < count); ++i) {
    msg::Scalar s;
    s.set_value(static_cast<double>(next_++));
    ctx.emit(out_, std::move(s));
  }
  if (count == 0 || next_ < count) ctx.schedule_tick(ctx.now_ns() + period_ns_);
  return Status::Ok();
}

}  // namespace pushflow::scalar_source
