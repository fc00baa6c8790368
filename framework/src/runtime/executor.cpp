// The Executor facade: one run of a graph, step by step. The steps live in the executor_*.cpp files beside this
// one (see executor_internal.h for which holds what).
#include <pushflow/runtime/executor.h>

#include "executor_internal.h"

#include <thread>

namespace pushflow::runtime {

struct Executor::Impl : internal::GraphRun {
  using GraphRun::GraphRun;
};

Executor::Executor(ResolvedGraph* graph) : impl_(std::make_unique<Impl>(graph)) {}
Executor::~Executor() = default;

Status Executor::run(const RunOptions& options, RunReport* report) {
  internal::GraphRun& ex = *impl_;
  *report = RunReport();
  ex.build(options.keep_trace);
  const int threads = ex.graph->executor.threads() > 0 ? ex.graph->executor.threads()
                                                       : static_cast<int>(std::thread::hardware_concurrency());
  report->threads = threads;
  PF_RETURN_IF_ERROR(ex.open_all());
  const int64_t wall0 = internal::wall_ns();
  ex.wall_start = wall0;
  // SIM: this thread joins the arena and works during wait_for_all. WALL: it only schedules ticks.
  internal::TbbArena arena(threads, /*caller_joins=*/ex.sim);
  arena.execute([&] {
    ex.build_flow_graph();
    if (ex.sim) ex.run_sim(options, report);
  });
  if (!ex.sim) ex.run_wall(options, report);
  arena.execute([&] { ex.flow->wait_for_all(); });
  return ex.finish(wall0, report);
}

}  // namespace pushflow::runtime
