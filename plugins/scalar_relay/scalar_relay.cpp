// scalar_relay: passes msg::Scalar through, times a gain. One hop of benchmark chains; a tap for debugging.
#include <pushflow/pushflow.h>

namespace pushflow {

class ScalarRelay : public Node {
 public:
  ScalarRelay() {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "value * gain, same timestamp");
    gain_ = declare_param<double>("gain", 1.0, "multiplier", {-1e9, 1e9});
  }

  Status open(Context& ctx) override {
    gain_value_ = ctx.param(gain_);
    return Status::Ok();
  }

  Status process(ProcessContext& ctx) override {
    msg::Scalar s = *ctx.input(in_);
    s.set_value(s.value() * gain_value_);
    ctx.emit(out_, std::move(s));
    return Status::Ok();
  }

 private:
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
  Param<double> gain_;
  double gain_value_ = 1.0;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::ScalarRelay, "Passes a msg::Scalar stream through, times a gain")
