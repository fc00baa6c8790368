// test_figures (test double): reads the graph's figures while it runs (Context::graph_figures), as a live viewer
// does, and records what it saw as figures of its own.
//   inputs:  in  msg::Scalar  EXACT: fires the node
//   figures: tick (1 per firing), seen_tick (the mean of its own `tick` as the figures gave it, from the second
//            firing on); at close: watched_invocations (the `watch` node's firings), watched_compute_ms (its compute
//            p50), latencies (how many latency pairs), latency_count (packets the first pair measured)
#include <pushflow/pushflow.h>

namespace pushflow {

class TestFigures : public Node {
 public:
  TestFigures() {
    in_ = declare_input<msg::Scalar>("in", "fires the node");
    bind_param("watch", &watch_, "the node whose figures are recorded at close");
  }

  Status process(ProcessContext& ctx) override {
    const GraphFigures figures = ctx.graph_figures();
    if (const auto it = figures.metrics.find(ctx.node_name() + ".tick"); it != figures.metrics.end())
      ctx.record_metric("seen_tick", it->second);
    ctx.record_metric("tick", 1.0);
    return Status::Ok();
  }

  Status close(Context& ctx) override {
    const GraphFigures figures = ctx.graph_figures();
    for (const GraphFigures::NodeFigures& n : figures.nodes)
      if (n.name == watch_) {
        ctx.record_metric("watched_invocations", static_cast<double>(n.invocations));
        ctx.record_metric("watched_compute_ms", n.compute_p50_ms);
      }
    ctx.record_metric("latencies", static_cast<double>(figures.latencies.size()));
    if (!figures.latencies.empty())
      ctx.record_metric("latency_count", static_cast<double>(figures.latencies[0].count));
    return Status::Ok();
  }

 private:
  std::string watch_;
  InputPort<msg::Scalar> in_;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TestFigures, "Test double: reads the graph's figures while it runs")
