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
        default: break;
      }
    }
    inputs_.push_back(std::move(in));
  }
}

bool InputAligner::push(int index, const Packet& packet, int64_t arrival_ns, int64_t arrival_wall_ns) {
  Input& in = inputs_[index];
  ++in.stats.received;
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
}

bool InputAligner::try_take(Firing* out) {
  if (drivers_.empty()) return false;
  for (;;) {
    // 1. EXACT inputs: all heads at one timestamp t; older heads can never match and are dropped.
    int64_t t = INT64_MIN;
    for (int d : drivers_) {
      if (inputs_[d].queue.empty()) return false;
      t = std::max(t, inputs_[d].queue.front().packet.stamp_ns);
    }
    bool aligned = true;
    for (int d : drivers_) {
      Input& in = inputs_[d];
      while (!in.queue.empty() && in.queue.front().packet.stamp_ns < t) drop_front(in, DropReason::kUnmatched);
      if (in.queue.empty()) return false;
      aligned = aligned && in.queue.front().packet.stamp_ns == t;
    }
    if (!aligned) continue;
    if (min_period_ns_ > 0 && last_fired_ns_ != INT64_MIN && t + min_period_ns_ / 20 < last_fired_ns_ + min_period_ns_) {
      drop_driver_heads(DropReason::kRateLimited);
      continue;
    }

    // 2. WAIT_UNTIL: the latest packet valid at or before t gates the firing.
    bool retry = false;
    for (int w : wait_until_) {
      Input& in = inputs_[w];
      if (in.queue.empty()) return false;
      if (in.queue.front().packet.stamp_ns > t) {
        drop_driver_heads(DropReason::kOlderThanWaitUntil);
        retry = true;
        break;
      }
      while (in.queue.size() >= 2 && in.queue[1].packet.stamp_ns <= t) drop_front(in, DropReason::kSuperseded);
    }
    if (retry) continue;

    // 3. LATEST_BEFORE: sample and hold, optionally interpolated against the first packet after t.
    std::vector<Packet>& sampled = out->inputs;  // reuses the caller's storage from firing to firing
    sampled.assign(inputs_.size(), Packet{});
    for (int l : latest_before_) {
      Input& in = inputs_[l];
      while (!in.queue.empty() && in.queue.front().packet.stamp_ns <= t) {
        in.held = in.queue.front();
        in.queue.pop_front();
      }
      if (in.held && (in.held->packet.stamp_ns == t || !in.config.interpolate)) {
        sampled[l] = in.held->packet;
      } else if (in.held && !in.queue.empty()) {
        const Packet& a = in.held->packet;
        const Packet& b = in.queue.front().packet;
        const double alpha = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
        sampled[l] = Packet{t, a.lineage_ns, in.config.type.interpolate(a.data.get(), b.data.get(), alpha)};
      } else if (!in.held && !in.config.required) {
        continue;  // an optional input with nothing at or before t yet is absent from this firing
      } else if (!in.held && !in.queue.empty()) {
        drop_driver_heads(DropReason::kNoSampleBefore);
        retry = true;
        break;
      } else {
        return false;  // waiting for the first sample, or for the one after t to interpolate
      }
    }
    if (retry) continue;

    // 4. NEAREST within tolerance, once the stream has reached t (so nothing nearer can still come).
    for (int n : nearest_) {
      Input& in = inputs_[n];
      const int64_t tol = in.config.tolerance_ns;
      while (!in.queue.empty() && in.queue.front().packet.stamp_ns < t - tol) drop_front(in, DropReason::kSuperseded);
      if (in.queue.empty() || in.queue.back().packet.stamp_ns < t) return false;
      const Queued* best = nullptr;
      for (const Queued& q : in.queue) {
        const int64_t err = std::llabs(q.packet.stamp_ns - t);
        if (err <= tol && (!best || err < std::llabs(best->packet.stamp_ns - t))) best = &q;
      }
      if (!best) {
        drop_driver_heads(DropReason::kNoMatchWithinTolerance);
        retry = true;
        break;
      }
      sampled[n] = best->packet;
    }
    if (retry) continue;

    // Fire: consume the EXACT and WAIT_UNTIL packets; sampled ones stay available for later firings.
    out->stamp_ns = t;
    last_fired_ns_ = t;
    out->oldest_arrival_ns = INT64_MAX;
    out->oldest_arrival_wall_ns = INT64_MAX;
    auto consume = [&](int index) {
      Input& in = inputs_[index];
      const Queued& q = in.queue.front();
      out->inputs[index] = q.packet;
      out->oldest_arrival_ns = std::min(out->oldest_arrival_ns, q.arrival_ns);
      out->oldest_arrival_wall_ns = std::min(out->oldest_arrival_wall_ns, q.arrival_wall_ns);
      in.queue.pop_front();
    };
    for (int d : drivers_) consume(d);
    for (int w : wait_until_) consume(w);
    out->lineage_ns = out->inputs[drivers_.front()].lineage_ns;
    return true;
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
