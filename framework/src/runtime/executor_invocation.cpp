// One process() call: guarded and timed for the profiler; on the SIM clock its compute may be charged to virtual
// time (the node is busy, its outputs leave later); then its outputs are routed, in the order they were emitted.
#include "executor_contexts.h"
#include "executor_guarded_call.h"

namespace pushflow::runtime::internal {

// Returns the next tick a source asked for.
std::optional<int64_t> GraphRun::fire(NodeRt& n, const Firing& f, uint64_t firing) {
  std::vector<Packet> local_outputs;
  std::vector<int> local_ports;
  std::vector<Packet>& outputs = n.serial ? n.output_buffer : local_outputs;
  std::vector<int>& ports = n.serial ? n.port_buffer : local_ports;
  FiringContext ctx(this, &n, &f, &outputs, &ports);
  const int64_t t0 = wall_ns();
  const int64_t fired_at = sim ? sim_now.load(std::memory_order_relaxed) : t0 - wall_start;
  const Status status = guarded_call(*n.spec, "process", [&] { return n.spec->node->process(ctx); });
  const int64_t t1 = wall_ns();
  profiler->record_firing(n.index, t0, t1, fired_at - f.oldest_arrival_ns, f.oldest_arrival_wall_ns, !status.ok());
  if (!status.ok()) n.log->error("at stamp {} ns: {}", f.stamp_ns, status.message());

  int64_t leave_at = fired_at;
  if (sim && !n.is_source) {
    const graph::ComputeCharge& charge = n.spec->charge;
    int64_t charged = 0;
    if (charge.mode() == graph::ComputeCharge::MEASURED) charged = t1 - t0;
    if (charge.mode() == graph::ComputeCharge::FIXED) charged = static_cast<int64_t>(charge.fixed_ms() * 1e6);
    if (charged > 0) {
      leave_at = fired_at + charged;
      {
        std::lock_guard<std::mutex> lock(n.mu);
        n.busy_until_ns = leave_at;
      }
      std::lock_guard<std::mutex> lock(pending_mu);
      pending.push_back({leave_at, n.index, firing, -1, -1, Packet{}});  // wake when done
    }
  }
  for (size_t k = 0; k < outputs.size(); ++k)
    deliver(n, ports[k], outputs[k], leave_at, t1, firing, static_cast<int>(k));
  outputs.clear();  // release payloads now, not at the thread's next firing
  return ctx.next_tick();
}

}  // namespace pushflow::runtime::internal
