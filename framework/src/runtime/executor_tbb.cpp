#include "executor_tbb.h"

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

namespace pushflow::runtime::internal {

struct TbbFlowGraph::Rep {
  // Declared before the nodes, so that the nodes go first: oneTBB nodes must not outlive their graph.
  tbb::flow::graph graph;
  std::vector<std::unique_ptr<tbb::flow::function_node<int64_t>>> nodes;
};

TbbFlowGraph::TbbFlowGraph(const std::vector<size_t>& concurrency, Body body) : rep_(std::make_unique<Rep>()) {
  auto shared_body = std::make_shared<const Body>(std::move(body));
  for (size_t i = 0; i < concurrency.size(); ++i) {
    const int node = static_cast<int>(i);
    rep_->nodes.push_back(std::make_unique<tbb::flow::function_node<int64_t>>(
        rep_->graph, concurrency[i], [shared_body, node](int64_t tick_ns) {
          (*shared_body)(node, tick_ns);
          return tbb::flow::continue_msg();
        }));
  }
}

TbbFlowGraph::~TbbFlowGraph() = default;

void TbbFlowGraph::put(int node, int64_t tick_ns) { rep_->nodes[node]->try_put(tick_ns); }

void TbbFlowGraph::wait_for_all() { rep_->graph.wait_for_all(); }

struct TbbArena::Rep {
  Rep(int threads, bool caller_joins)
      : allow(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads) + 1),
        arena(threads, caller_joins ? 1 : 0) {}
  tbb::global_control allow;
  tbb::task_arena arena;
};

TbbArena::TbbArena(int threads, bool caller_joins) : rep_(std::make_unique<Rep>(threads, caller_joins)) {}
TbbArena::~TbbArena() = default;

void TbbArena::execute(const std::function<void()>& f) { rep_->arena.execute(f); }

}  // namespace pushflow::runtime::internal
