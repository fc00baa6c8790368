// test_sampler (test double): a node whose inputs declare each kind of default wiring, and whose parameters are
// bound to an options struct, for tests of the validator's wiring defaults and of parameter binding and checks
// (`window` and `offset` are there to be checked: they change nothing).
//   inputs:  drive   msg::Scalar  EXACT: fires the node
//            held    msg::Scalar  LATEST_BEFORE (declared)
//            smooth  msg::Scalar  LATEST_BEFORE, interpolated, optional (declared)
//   outputs: out     msg::Scalar  gain * (drive + held [+ smooth]), or drive - held in mode "difference"
#include <pushflow/pushflow.h>

namespace pushflow {

class TestSampler : public Node {
 public:
  enum class Mode { kSum, kDifference };
  struct Options {
    double gain = 1.0;
    int64_t repeat = 1;  // emits this many copies
    Mode mode = Mode::kSum;
    double window_min = 0.0, window_max = 1.0;
    Eigen::Vector2d offset{0.0, 0.0};
  };

  TestSampler() {
    drive_ = declare_input<msg::Scalar>("drive", "fires the node");
    held_ = declare_input<msg::Scalar>("held", "a sampled stream", InputWiring::latest_before());
    smooth_ = declare_input<msg::Scalar>("smooth", "an interpolated sampled stream",
                                         InputWiring::latest_before().interpolated().optional());
    out_ = declare_output<msg::Scalar>("out", "gain * (drive + held [+ smooth])");
    bind_param("gain", &options_.gain, "multiplier", {-100, 100});
    bind_param("repeat", &options_.repeat, "copies per firing", {1, 10});
    bind_choice("mode", &options_.mode, {{"sum", Mode::kSum}, {"difference", Mode::kDifference}},
                "sum: drive + held (+ smooth); difference: drive - held");
    bind_range("window", &options_.window_min, &options_.window_max, "a range", {0, 10});
    bind_param("offset", &options_.offset, "a 2-vector", {-10, 10});
  }

  Status process(ProcessContext& ctx) override {
    const double drive = ctx.input(drive_)->value(), held = ctx.input(held_)->value();
    double value = options_.mode == Mode::kSum ? drive + held : drive - held;
    if (const msg::Scalar* smooth = ctx.input(smooth_); smooth && options_.mode == Mode::kSum) value += smooth->value();
    msg::Scalar s;
    s.set_value(options_.gain * value);
    for (int64_t i = 0; i < options_.repeat; ++i) ctx.emit(out_, s);
    return Status::Ok();
  }

 private:
  Options options_;
  InputPort<msg::Scalar> drive_, held_, smooth_;
  OutputPort<msg::Scalar> out_;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TestSampler, "Test double: inputs with declared wiring, parameters bound to options")
