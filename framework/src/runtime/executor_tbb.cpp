#include "executor_tbb.h"

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace pushflow::runtime::internal {
namespace {

// A libtbb that is not built for ThreadSanitizer hides from it the order oneTBB guarantees: what a thread did before
// try_put (or arena.execute) happens before the body runs, and every body happens before wait_for_all (or execute)
// returns. Under TSan these calls state that order, on one address per direction for all graphs: coarser than
// oneTBB's, never finer. Elsewhere they compile to nothing.
char g_put_order, g_done_order;

void order_release(char* order) {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(order);
#else
  (void)order;
#endif
}

void order_acquire(char* order) {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(order);
#else
  (void)order;
#endif
}

}  // namespace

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
          order_acquire(&g_put_order);
          (*shared_body)(node, tick_ns);
          order_release(&g_done_order);
          return tbb::flow::continue_msg();
        }));
  }
}

TbbFlowGraph::~TbbFlowGraph() = default;

void TbbFlowGraph::put(int node, int64_t tick_ns) {
  order_release(&g_put_order);
  rep_->nodes[node]->try_put(tick_ns);
}

void TbbFlowGraph::wait_for_all() {
  rep_->graph.wait_for_all();
  order_acquire(&g_done_order);
}

struct TbbArena::Rep {
  Rep(int threads, bool caller_joins)
      : allow(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads) + 1),
        arena(threads, caller_joins ? 1 : 0) {}
  tbb::global_control allow;
  tbb::task_arena arena;
};

TbbArena::TbbArena(int threads, bool caller_joins) : rep_(std::make_unique<Rep>(threads, caller_joins)) {}
TbbArena::~TbbArena() = default;

// The arena may run `f` on one of its workers (WALL: the caller takes no slot), so the same order applies. The
// functor is built before the release: the worker reads it (its capture of `f`) too.
void TbbArena::execute(const std::function<void()>& f) {
  const auto body = [&f] {
    order_acquire(&g_put_order);
    f();
    order_release(&g_done_order);
  };
  order_release(&g_put_order);
  rep_->arena.execute(body);
  order_acquire(&g_done_order);
}

}  // namespace pushflow::runtime::internal
