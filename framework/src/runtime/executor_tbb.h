#pragma once
// The executor's only contact with oneTBB: a flow graph of one function_node per graph node, and the task arena a
// run executes in. Nothing else in the executor includes a TBB header, and no TBB port or tuple reaches plugins.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace pushflow::runtime::internal {

class TbbFlowGraph {
 public:
  // Called for every token put to a node, on a worker thread: (node index, tick time; 0 for non-sources).
  using Body = std::function<void(int node, int64_t tick_ns)>;

  // concurrency[i]: how many tokens node i may run at once. Construct inside the arena that is to run the tasks.
  TbbFlowGraph(const std::vector<size_t>& concurrency, Body body);
  ~TbbFlowGraph();
  TbbFlowGraph(const TbbFlowGraph&) = delete;
  TbbFlowGraph& operator=(const TbbFlowGraph&) = delete;

  // Queues one token for `node`; thread-safe.
  void put(int node, int64_t tick_ns);
  // Returns once every queued token (and every token those put) has run; the caller's thread helps.
  void wait_for_all();

 private:
  struct Rep;
  std::unique_ptr<Rep> rep_;
};

// A task arena of `threads` workers. `caller_joins`: the thread calling execute() takes one of the slots and works
// while it waits (the SIM loop); otherwise every slot is left to workers (the WALL loop only schedules ticks).
class TbbArena {
 public:
  TbbArena(int threads, bool caller_joins);
  ~TbbArena();
  TbbArena(const TbbArena&) = delete;
  TbbArena& operator=(const TbbArena&) = delete;

  void execute(const std::function<void()>& f);

 private:
  struct Rep;
  std::unique_ptr<Rep> rep_;
};

}  // namespace pushflow::runtime::internal
