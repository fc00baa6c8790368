// Delivery and backpressure: an output packet goes to every connected input of its port. On the WALL clock it is
// queued at once and wakes the consumer; on the SIM clock it waits in `pending` for the loop's next delta cycle. A
// consumer's BLOCK queue at capacity sets its input_full flag, which holds the producer back before its next firing,
// until the consumer makes room and wakes it.
#include "executor_internal.h"

namespace pushflow::runtime::internal {

bool GraphRun::blocked_downstream(const NodeRt& n) const {
  for (const Subscriber& s : n.block_consumers)
    if (nodes[s.node]->input_full[s.input].load(std::memory_order_acquire)) return true;
  return false;
}

// Refreshes a node's BLOCK flags after its queues changed; wakes producers that may run again. Holds n.mu.
void GraphRun::refresh_full_flags(NodeRt& n) {
  for (size_t p = 0; p < n.aligner->num_inputs(); ++p) {
    const bool full = n.aligner->blocked(static_cast<int>(p));
    const bool was = n.input_full[p].exchange(full, std::memory_order_acq_rel);
    if (was && !full) {
      NodeRt& producer = *nodes[n.spec->inputs[p].from_node];
      if (producer.is_source) tick_cv.notify_all();
      else wake(producer);
    }
  }
}

// `wall`: the wall clock now, as the caller already read it.
void GraphRun::push_to(const Subscriber& s, const Packet& p, int64_t wall) {
  NodeRt& consumer = *nodes[s.node];
  const int64_t graph_time = sim ? sim_now.load(std::memory_order_relaxed) : wall - wall_start;
  std::lock_guard<std::mutex> lock(consumer.mu);
  consumer.aligner->push(s.input, p, graph_time, wall);
  if (consumer.aligner->blocked(s.input)) consumer.input_full[s.input].store(true, std::memory_order_release);
}

// Per output port, stamps must not decrease. Returns true when `p` keeps the order; otherwise the packet is counted
// as kStampDecreased on every input it would have reached, and the first such packet of the port is logged.
bool GraphRun::admit_stamp(NodeRt& producer, int port, const Packet& p) {
  OutputRt& out = producer.outputs[port];
  int64_t last = out.last_stamp_ns.load(std::memory_order_acquire);
  while (p.stamp_ns >= last)
    if (out.last_stamp_ns.compare_exchange_weak(last, p.stamp_ns, std::memory_order_acq_rel)) return true;
  for (const Subscriber& s : out.subscribers) {
    NodeRt& consumer = *nodes[s.node];
    std::lock_guard<std::mutex> lock(consumer.mu);
    consumer.aligner->refuse(s.input, DropReason::kStampDecreased);
  }
  if (!out.warned_stamp_decreased.exchange(true, std::memory_order_acq_rel)) {
    producer.log->warn(
        "output '{}': timestamp {} ns is older than the previous {} ns; packet dropped (counted as {} on each edge; "
        "further ones on this port are counted, not logged)",
        producer.spec->contract().outputs[port].name, p.stamp_ns, last, to_string(DropReason::kStampDecreased));
  }
  return false;
}

void GraphRun::deliver(NodeRt& producer, int port, const Packet& p, int64_t at_ns, int64_t wall,
                             uint64_t firing, int order) {
  if (!admit_stamp(producer, port, p)) return;
  if (profiler->tracks_lineage(producer.index)) profiler->record_emission(producer.index, p.lineage_ns, at_ns);
  if (sim) {
    std::lock_guard<std::mutex> lock(pending_mu);
    pending.push_back({at_ns, producer.index, firing, order, port, p});
    return;
  }
  for (const Subscriber& s : producer.outputs[port].subscribers) {
    push_to(s, p, wall);
    wake(*nodes[s.node], s.node == producer.inline_successor);
  }
}

}  // namespace pushflow::runtime::internal
