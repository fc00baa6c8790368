#include "moving_average_node.h"

#include <utility>

namespace example {

MovingAverageNode::MovingAverageNode() {
  in_ = declare_input<pushflow::msg::Scalar>("in", "the stream to average");
  out_ = declare_output<pushflow::msg::Scalar>("out", "mean of the last `window` values, same timestamp");
  bind_param("window", &options_.window, "values averaged, the newest included", {1, 1e6});
}

pushflow::Status MovingAverageNode::process(pushflow::ProcessContext& ctx) {
  const double value = ctx.input(in_)->value();
  recent_.push_back(value);
  sum_ += value;
  if (static_cast<int64_t>(recent_.size()) > options_.window) {
    sum_ -= recent_.front();
    recent_.pop_front();
  }
  ++count_;
  pushflow::msg::Scalar out;
  out.set_value(sum_ / static_cast<double>(recent_.size()));
  ctx.emit(out_, std::move(out));
  return pushflow::Status::Ok();
}

pushflow::Status MovingAverageNode::close(pushflow::Context& ctx) {
  ctx.log().info("moving_average: {} values, last mean {:.2f}", count_,
                 recent_.empty() ? 0.0 : sum_ / static_cast<double>(recent_.size()));
  return pushflow::Status::Ok();
}

}  // namespace example
