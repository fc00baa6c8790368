// test_stamp_shift (test double): re-stamps a scalar stream by a fixed shift, like a predictor that emits the
// value valid at t + dt.
#include <pushflow/pushflow.h>

namespace pushflow {

class TestStampShift : public Node {
 public:
  struct Options {
    int64_t shift_ns = 0;  // timestamp shift, ns
  };

  TestStampShift() {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "the same value, stamped stamp + shift_ns");
    pose_ = declare_output<msg::Pose>("as_pose", "never emitted: a port of another type, for validator tests");
    bind_param("shift_ns", &options_.shift_ns, "timestamp shift", {-1e12, 1e12});
  }
  Status process(ProcessContext& ctx) override {
    msg::Scalar s = *ctx.input(in_);
    const int64_t stamp = ctx.stamp_ns() + options_.shift_ns;
    s.mutable_header()->set_stamp_ns(stamp);
    ctx.emit(out_, std::move(s), stamp);
    return Status::Ok();
  }

 private:
  Options options_;
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
  OutputPort<msg::Pose> pose_;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TestStampShift, "Test double: shifts timestamps by a fixed amount")
