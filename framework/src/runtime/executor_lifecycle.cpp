// Lifecycle: open every node before the run, in graph order; close every node that opened, after it. An open that
// fails closes those already open and stops the graph before it runs; a close that fails is logged.
#include "executor_contexts.h"
#include "executor_guarded_call.h"

namespace pushflow::runtime::internal {

Status GraphRun::open_all() {
  for (auto& n : nodes) {
    LifecycleContext ctx(this, n.get(), 0);
    const Status s = guarded_call(*n->spec, "open", [&] { return n->spec->node->open(ctx); });
    if (!s.ok()) {
      close_all();
      return StatusBuilder() << n->spec->location.str() << ": " << s.message();
    }
    n->opened = true;
  }
  return Status::Ok();
}

void GraphRun::close_all() {
  for (auto& n : nodes) {
    if (!n->opened) continue;
    LifecycleContext ctx(this, n.get(), now());
    const Status s = guarded_call(*n->spec, "close", [&] { return n->spec->node->close(ctx); });
    if (!s.ok()) n->log->error("{}", s.message());
    n->opened = false;
  }
}

}  // namespace pushflow::runtime::internal
