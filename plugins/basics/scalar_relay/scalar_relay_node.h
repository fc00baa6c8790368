#pragma once
// scalar_relay: passes msg::Scalar through, times a gain. One hop of benchmark chains; a tap for debugging.
//
//   in (Scalar, EXACT: drives) --> [ scalar_relay ] --> out (Scalar, value * gain, same timestamp)
//
// Example config:
//   node { name: "double" plugin: "scalar_relay" param { key: "gain" value: "2" }
//          input { port: "in" from: "counter.out" } }

#include <pushflow/pushflow.h>

namespace pushflow::scalar_relay {

struct ScalarRelayOptions {
  double gain = 1.0;  // multiplier
};

class ScalarRelayNode : public Node {
 public:
  ScalarRelayNode();
  Status process(ProcessContext& ctx) override;

 private:
  ScalarRelayOptions options_;
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
};

}  // namespace pushflow::scalar_relay
