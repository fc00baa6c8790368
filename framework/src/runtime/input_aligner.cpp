#include <pushflow/runtime/input_aligner.h>

#include <algorithm>
#include <sstream>

namespace pushflow::runtime {

const char* to_string(DropReason reason) {
  switch (reason) {
    case DropReason::kOverflowDropOldest: return "overflow_drop_oldest";
    case DropReason::kOverflowDropNewest: return "overflow_drop_newest";
    case DropReason::kUnmatched: return "unmatched";
    case DropReason::kOlderThanWaitUntil: return "older_than_wait_until";
    case DropReason::kNoSampleBefore: return "no_sample_before";
    case DropReason::kNoMatchWithinTolerance: return "no_match_within_tolerance";
    case DropReason::kSuperseded: return "superseded";
    case DropReason::kStampDecreased: return "stamp_decreased";
    case DropReason::kLeftAtShutdown: return "left_at_shutdown";
    case DropReason::kRateLimited: return "rate_limited";
    case DropReason::kCount: break;
  }
  return "?";
}

uint64_t InputStats::total_drops() const {
  uint64_t n = 0;
  for (uint64_t d : drops) n += d;
  return n;
}

InputAligner::InputAligner(std::vector<InputConfig> inputs, int64_t min_period_ns) : min_period_ns_(min_period_ns) {
  for (size_t i = 0; i < inputs.size(); ++i) {
    Input in;
    in.config = std::move(inputs[i]);
    if (in.config.connected) {
      switch (in.config.policy) {
        case graph::EXACT: drivers_.push_back(static_cast<int>(i)); break;
        case graph::WAIT_UNTIL: wait_until_.push_back(static_cast<int>(i)); break;
        case graph::LATEST_BEFORE: latest_before_.push_back(static_cast<int>(i)); break;
        case graph::NEAREST: nearest_.push_back(static_cast<int>(i)); break;
        case graph::ANY: merged_.push_back(static_cast<int>(i)); break;
        default: break;
      }
    }
    inputs_.push_back(std::move(in));
  }
}

bool InputAligner::push(int index, const Packet& packet, int64_t arrival_ns, int64_t arrival_wall_ns) {
  Input& in = inputs_[index];
  ++in.stats.received;
  in.stats.age_ns.record(arrival_ns - packet.stamp_ns);
  if (packet.stamp_ns < in.last_stamp_ns) {
    count(in, DropReason::kStampDecreased);
    return false;
  }
  in.last_stamp_ns = packet.stamp_ns;
  if (in.queue.size() >= in.config.capacity) {
    if (in.config.overflow == graph::Queue::DROP_NEWEST) {
      count(in, DropReason::kOverflowDropNewest);
      return false;
    }
    if (in.config.overflow == graph::Queue::DROP_OLDEST) drop_front(in, DropReason::kOverflowDropOldest);
    // BLOCK: accepted; the producer is held back before its next firing (see blocked()).
  }
  in.queue.push_back({packet, arrival_ns, arrival_wall_ns});
  in.stats.max_depth = std::max<uint64_t>(in.stats.max_depth, in.queue.size());
  return true;
}

bool InputAligner::blocked(int index) const {
  const Input& in = inputs_[index];
  return in.config.overflow == graph::Queue::BLOCK && in.queue.size() >= in.config.capacity;
}

size_t InputAligner::queued() const {
  size_t n = 0;
  for (const Input& in : inputs_) n += in.queue.size();
  return n;
}

void InputAligner::drop_front(Input& in, DropReason reason) {
  in.queue.pop_front();
  count(in, reason);
}

void InputAligner::drop_driver_heads(DropReason reason) {
  for (int d : drivers_) drop_front(inputs_[d], reason);
  if (merged_head_ >= 0) drop_front(inputs_[merged_head_], reason);
}

void InputAligner::take_latest(Firing* out) {
  out->inputs.assign(inputs_.size(), Packet{});
  for (size_t i = 0; i < inputs_.size(); ++i) {
    Input& in = inputs_[i];
    if (!in.queue.empty()) {
      in.held = in.queue.back();
      in.queue.clear();
    }
    if (in.held) out->inputs[i] = in.held->packet;
  }
  mark_new(/*source=*/true, out);
}

// A packet is new unless the previous firing got the same one (the same payload at the same stamp). Only sampled
// inputs (LATEST_BEFORE, NEAREST, every input of a source) can hand one packet to several firings; the packets of
// the others are consumed by their one firing.
void InputAligner::mark_new(bool source, Firing* out) {
  out->is_new.assign(inputs_.size(), false);
  for (size_t i = 0; i < inputs_.size(); ++i) {
    const Packet& p = out->inputs[i];
    Input& in = inputs_[i];
    const graph::Policy policy = in.config.policy;
    if (!source && policy != graph::LATEST_BEFORE && policy != graph::NEAREST) {
      out->is_new[i] = p.data != nullptr;
      continue;
    }
    out->is_new[i] = p.data && (p.data != in.last_given.data || p.stamp_ns != in.last_given.stamp_ns);
    in.last_given = p;
  }
}

void InputAligner::refuse(int index, DropReason reason) {
  Input& in = inputs_[index];
  ++in.stats.received;
  count(in, reason);
}

// Stage 1, EXACT inputs. Contract: on kPass, every EXACT head has stamp *t, the largest head stamp; heads older than
// that can never match and are dropped (kUnmatched). kRetry when dropping left the heads at different stamps; kWait
// when an EXACT queue is empty.
InputAligner::Stage InputAligner::align_exact(int64_t* t) {
  *t = INT64_MIN;
  for (int d : drivers_) {
    if (inputs_[d].queue.empty()) return Stage::kWait;
    *t = std::max(*t, inputs_[d].queue.front().packet.stamp_ns);
  }
  bool aligned = true;
  for (int d : drivers_) {
    Input& in = inputs_[d];
    while (!in.queue.empty() && in.queue.front().packet.stamp_ns < *t) drop_front(in, DropReason::kUnmatched);
    if (in.queue.empty()) return Stage::kWait;
    aligned = aligned && in.queue.front().packet.stamp_ns == *t;
  }
  return aligned ? Stage::kPass : Stage::kRetry;
}

// Stage 1 for a node with ANY inputs (a merge): the firing is for the oldest head among them. Contract: on kPass,
// *t is that head's stamp and merged_head_ its input (the one packet this firing consumes); kWait when every ANY
// queue is empty.
InputAligner::Stage InputAligner::take_merged(int64_t* t) {
  merged_head_ = -1;
  for (int m : merged_) {
    const Input& in = inputs_[m];
    if (in.queue.empty()) continue;
    if (merged_head_ < 0 || in.queue.front().packet.stamp_ns < *t) {
      merged_head_ = m;
      *t = in.queue.front().packet.stamp_ns;
    }
  }
  return merged_head_ < 0 ? Stage::kWait : Stage::kPass;
}

// The node's max_rate_hz. Contract: kPass unless t comes too soon after the last firing (with 5 % slack for jitter);
// then the EXACT heads at t are dropped (kRateLimited) and the result is kRetry.
InputAligner::Stage InputAligner::limit_rate(int64_t t) {
  if (min_period_ns_ <= 0 || last_fired_ns_ == INT64_MIN || t + min_period_ns_ / 20 >= last_fired_ns_ + min_period_ns_)
    return Stage::kPass;
  drop_driver_heads(DropReason::kRateLimited);
  return Stage::kRetry;
}

// Stage 2, WAIT_UNTIL inputs: the latest packet valid at or before t gates the firing. Contract: on kPass, each
// WAIT_UNTIL head is the latest packet at or before t (older ones are dropped, kSuperseded), to be consumed with the
// firing. kRetry when a head is after t: the EXACT heads are older than it and are dropped (kOlderThanWaitUntil).
// kWait when a WAIT_UNTIL queue is empty.
InputAligner::Stage InputAligner::gate_wait_until(int64_t t) {
  for (int w : wait_until_) {
    Input& in = inputs_[w];
    if (in.queue.empty()) return Stage::kWait;
    if (in.queue.front().packet.stamp_ns > t) {
      drop_driver_heads(DropReason::kOlderThanWaitUntil);
      return Stage::kRetry;
    }
    while (in.queue.size() >= 2 && in.queue[1].packet.stamp_ns <= t) drop_front(in, DropReason::kSuperseded);
  }
  return Stage::kPass;
}

// Stage 3, LATEST_BEFORE inputs: sample and hold, optionally interpolated against the first packet after t.
// Contract: every packet at or before t moves to `held` (it stays usable by later firings); on kPass,
// (*sampled)[input] is the held packet, or the interpolated one stamped t, or empty for an optional input with
// nothing at or before t yet. kRetry when the stream starts after t (the EXACT heads are dropped, kNoSampleBefore);
// kWait for the first sample, or for the one after t to interpolate against.
InputAligner::Stage InputAligner::sample_latest_before(int64_t t, std::vector<Packet>* sampled) {
  for (int l : latest_before_) {
    Input& in = inputs_[l];
    while (!in.queue.empty() && in.queue.front().packet.stamp_ns <= t) {
      in.held = in.queue.front();
      in.queue.pop_front();
    }
    if (in.held && (in.held->packet.stamp_ns == t || !in.config.interpolate)) {
      (*sampled)[l] = in.held->packet;
    } else if (in.held && !in.queue.empty()) {
      const Packet& a = in.held->packet;
      const Packet& b = in.queue.front().packet;
      const double alpha = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
      (*sampled)[l] = Packet{t, a.lineage_ns, in.config.type.interpolate(a.data.get(), b.data.get(), alpha)};
    } else if (!in.held && !in.config.required) {
      continue;  // an optional input with nothing at or before t yet is absent from this firing
    } else if (!in.held && !in.queue.empty()) {
      drop_driver_heads(DropReason::kNoSampleBefore);
      return Stage::kRetry;
    } else {
      return Stage::kWait;
    }
  }
  return Stage::kPass;
}

// Stage 4, NEAREST inputs within tolerance, once the stream has reached t (so nothing nearer can still come).
// Contract: packets older than t - tolerance are dropped (kSuperseded); on kPass, (*sampled)[input] is the packet
// nearest t, which stays queued for later firings. kRetry when none is within tolerance (the EXACT heads are
// dropped, kNoMatchWithinTolerance); kWait while the stream has not reached t.
InputAligner::Stage InputAligner::match_nearest(int64_t t, std::vector<Packet>* sampled) {
  for (int n : nearest_) {
    Input& in = inputs_[n];
    const int64_t tol = in.config.tolerance_ns;
    while (!in.queue.empty() && in.queue.front().packet.stamp_ns < t - tol) drop_front(in, DropReason::kSuperseded);
    if (in.queue.empty() || in.queue.back().packet.stamp_ns < t) return Stage::kWait;
    const Queued* best = nullptr;
    for (const Queued& q : in.queue) {
      const int64_t err = std::llabs(q.packet.stamp_ns - t);
      if (err <= tol && (!best || err < std::llabs(best->packet.stamp_ns - t))) best = &q;
    }
    if (!best) {
      drop_driver_heads(DropReason::kNoMatchWithinTolerance);
      return Stage::kRetry;
    }
    (*sampled)[n] = best->packet;
  }
  return Stage::kPass;
}

// The firing at t: consumes the EXACT and WAIT_UNTIL heads into `out`; sampled packets stay for later firings.
void InputAligner::consume(int64_t t, Firing* out) {
  out->stamp_ns = t;
  last_fired_ns_ = t;
  out->oldest_arrival_ns = INT64_MAX;
  out->oldest_arrival_wall_ns = INT64_MAX;
  auto take_head = [&](int index) {
    Input& in = inputs_[index];
    const Queued& q = in.queue.front();
    out->inputs[index] = q.packet;
    out->oldest_arrival_ns = std::min(out->oldest_arrival_ns, q.arrival_ns);
    out->oldest_arrival_wall_ns = std::min(out->oldest_arrival_wall_ns, q.arrival_wall_ns);
    in.queue.pop_front();
  };
  for (int d : drivers_) take_head(d);
  for (int w : wait_until_) take_head(w);
  if (merged_head_ >= 0) take_head(merged_head_);
  out->lineage_ns = out->inputs[drivers_.empty() ? merged_head_ : drivers_.front()].lineage_ns;
}

bool InputAligner::try_take(Firing* out) {
  if (drivers_.empty() && merged_.empty()) return false;
  for (;;) {
    int64_t t = INT64_MIN;
    Stage stage = drivers_.empty() ? take_merged(&t) : align_exact(&t);
    if (stage == Stage::kPass) stage = limit_rate(t);
    if (stage == Stage::kPass) stage = gate_wait_until(t);
    if (stage == Stage::kPass) {
      out->inputs.assign(inputs_.size(), Packet{});  // reuses the caller's storage from firing to firing
      stage = sample_latest_before(t, &out->inputs);
    }
    if (stage == Stage::kPass) stage = match_nearest(t, &out->inputs);
    if (stage == Stage::kWait) return false;
    if (stage == Stage::kPass) {
      consume(t, out);
      mark_new(/*source=*/false, out);
      return true;
    }
  }
}

std::string InputAligner::describe_waiting() const {
  std::ostringstream s;
  for (const Input& in : inputs_) {
    if (!in.config.connected) continue;
    s << "input '" << in.config.name << "' (" << graph::Policy_Name(in.config.policy) << "): ";
    if (in.queue.empty()) {
      s << "empty";
      if (in.held) s << ", holding stamp " << in.held->packet.stamp_ns << " ns";
    } else {
      s << in.queue.size() << "/" << in.config.capacity << " queued, stamps " << in.queue.front().packet.stamp_ns
        << ".." << in.queue.back().packet.stamp_ns << " ns";
      if (in.queue.size() >= in.config.capacity) s << " (full, " << graph::Queue::Overflow_Name(in.config.overflow) << ")";
    }
    s << "; ";
  }
  return s.str();
}

void InputAligner::account_leftovers() {
  for (Input& in : inputs_) {
    in.stats.drops[static_cast<size_t>(DropReason::kLeftAtShutdown)] += in.queue.size();
    in.queue.clear();
  }
}

}  // namespace pushflow::runtime
