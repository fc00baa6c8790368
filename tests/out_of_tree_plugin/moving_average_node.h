#pragma once
// moving_average: the mean of the last `window` values of a msg::Scalar stream, at each input's timestamp. Built
// outside the pushflow tree, against an installed pushflow (see README.md).
//
//   in (Scalar, EXACT: drives) --> [ moving_average ] --> out (Scalar, mean of the last `window` values)
//
// Example config:
//   node { name: "avg" plugin: "moving_average" param { key: "window" value: "4" }
//          input { port: "in" from: "counter.out" } }

#include <pushflow/pushflow.h>

#include <cstdint>
#include <deque>

namespace example {

struct MovingAverageOptions {
  int64_t window = 4;  // values averaged, the newest included
};

class MovingAverageNode : public pushflow::Node {
 public:
  MovingAverageNode();
  pushflow::Status process(pushflow::ProcessContext& ctx) override;
  pushflow::Status close(pushflow::Context& ctx) override;

 private:
  MovingAverageOptions options_;
  pushflow::InputPort<pushflow::msg::Scalar> in_;
  pushflow::OutputPort<pushflow::msg::Scalar> out_;
  std::deque<double> recent_;
  double sum_ = 0.0;
  int64_t count_ = 0;
};

}  // namespace example
