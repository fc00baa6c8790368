#pragma once
// scalar_source: emits a counter as msg::Scalar, at a rate or as fast as backpressure allows. Benchmark traffic
// and a stand-in sensor for trying graphs out.
//
//   [ scalar_source ] --> out (Scalar 0, 1, 2, ..., `burst` per tick, every 1 / rate_hz)
//
// Example config:
//   node { name: "counter" plugin: "scalar_source" param { key: "rate_hz" value: "100" } }

#include <pushflow/pushflow.h>

#include <cstdint>

namespace pushflow::scalar_source {

struct ScalarSourceOptions {
  int64_t count = 100;   // values to emit; 0 = until the graph stops
  double rate_hz = 10.0;  // ticks per second, Hz; 0 = tick again at once
  int64_t burst = 1;     // values emitted per tick (same timestamp)
};

class ScalarSourceNode : public Node {
 public:
  ScalarSourceNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;

 private:
  ScalarSourceOptions options_;
  OutputPort<msg::Scalar> out_;
  int64_t period_ns_ = 0, next_ = 0;
};

}  // namespace pushflow::scalar_source
