// test_recorder (test double): a sink that writes one line per firing to a file, for assertions on what the
// executor delivered: "stamp a:<stamp>:<value> b:<stamp>:<value> c:<stamp>:<value> new:<inputs>" ("-" for an absent
// input; <inputs> names those whose packet is new to this firing, ProcessContext::is_new, or is "-").
#include <pushflow/pushflow.h>

#include <fstream>
#include <sstream>

namespace pushflow {

class TestRecorder : public Node {
 public:
  struct Options {
    std::string path;            // file to write (required)
    int64_t fail_at_value = -1;  // return an error when input a carries this value; -1 = never
  };

  TestRecorder() {
    a_ = declare_input<msg::Scalar>("a", "drives the recorder");
    b_ = declare_input<msg::Scalar>("b", "optional second input", InputWiring::exact().optional());
    c_ = declare_input<msg::Scalar>("c", "optional third input", InputWiring::exact().optional());
    bind_required_param("path", &options_.path, "file to write");
    bind_param("fail_at_value", &options_.fail_at_value, "return an error when input a carries this value",
               {-1, 1e12});
  }
  Status open(Context&) override {
    out_.open(options_.path);
    PF_CHECK(out_.good()) << "cannot write " << options_.path;
    return Status::Ok();
  }
  Status process(ProcessContext& ctx) override {
    std::ostringstream line;
    line.precision(17);
    line << ctx.stamp_ns();
    write(line, "a", ctx.input(a_), ctx.input_stamp_ns(a_));
    write(line, "b", ctx.input(b_), ctx.input_stamp_ns(b_));
    write(line, "c", ctx.input(c_), ctx.input_stamp_ns(c_));
    const std::string fresh = std::string(ctx.is_new(a_) ? "a" : "") + (ctx.is_new(b_) ? "b" : "") +
                              (ctx.is_new(c_) ? "c" : "");
    line << " new:" << (fresh.empty() ? "-" : fresh);
    out_ << line.str() << "\n";
    ++lines_;
    if (options_.fail_at_value >= 0 && ctx.input(a_)->value() == static_cast<double>(options_.fail_at_value))
      return Status::Error("asked to fail at this value");
    return Status::Ok();
  }
  Status close(Context& ctx) override {
    ctx.record_metric("lines", static_cast<double>(lines_));
    out_.close();
    return Status::Ok();
  }

 private:
  static void write(std::ostream& o, const char* name, const msg::Scalar* s, std::optional<int64_t> stamp) {
    o << " " << name << ":";
    if (s) o << *stamp << ":" << s->value();
    else o << "-";
  }
  Options options_;
  InputPort<msg::Scalar> a_, b_, c_;
  std::ofstream out_;
  int64_t lines_ = 0;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TestRecorder, "Test double: writes what it receives to a file")
