#include "scalar_relay_node.h"

namespace pushflow::scalar_relay {

ScalarRelayNode::ScalarRelayNode() {
  in_ = declare_input<msg::Scalar>("in", "value");
  out_ = declare_output<msg::Scalar>("out", "value * gain, same timestamp");
  bind_param("gain", &options_.gain, "multiplier", {-1e9, 1e9});
}

Status ScalarRelayNode::process(ProcessContext& ctx) {
  msg::Scalar s = *ctx.input(in_);
  s.set_value(s.value() * options_.gain);
  ctx.emit(out_, std::move(s));
  return Status::Ok();
}

}  // namespace pushflow::scalar_relay
