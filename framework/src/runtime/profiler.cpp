#include <pushflow/runtime/profiler.h>

#include <algorithm>
#include <cmath>

namespace pushflow::runtime {

int Histogram::bucket_of(uint64_t v) {
  if (v < (1u << kSubBits)) return static_cast<int>(v);
  const int exponent = 63 - __builtin_clzll(v);  // >= kSubBits
  const int shift = exponent - kSubBits;
  const int sub = static_cast<int>((v >> shift) & ((1u << kSubBits) - 1));
  return ((shift + 1) << kSubBits) + sub;
}

uint64_t Histogram::bucket_upper(int b) {
  if (b < (1 << kSubBits)) return static_cast<uint64_t>(b);
  const int shift = (b >> kSubBits) - 1;
  const uint64_t sub = static_cast<uint64_t>(b & ((1 << kSubBits) - 1));
  return (((1ull << kSubBits) + sub + 1) << shift) - 1;
}

void Histogram::record(int64_t value_ns) {
  const int64_t v = std::max<int64_t>(0, value_ns);
  ++buckets_[std::min(bucket_of(static_cast<uint64_t>(v)), kBuckets - 1)];
  ++count_;
  sum_ += v;
  min_ = std::min(min_, v);
  max_ = std::max(max_, v);
}

int64_t Histogram::quantile(double q) const {
  if (count_ == 0) return 0;
  const uint64_t rank = std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_))));
  uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[b];
    if (seen >= rank) return std::min<int64_t>(static_cast<int64_t>(bucket_upper(b)), max_);
  }
  return max_;
}

Profiler::Profiler(int num_nodes, const std::vector<std::pair<int, int>>& latency_pairs, bool enabled,
                   bool keep_trace, uint32_t max_trace_events)
    : enabled_(enabled),
      keep_trace_(keep_trace && enabled),
      max_trace_events_(max_trace_events ? max_trace_events : 1'000'000),
      nodes_(num_nodes),
      lineage_nodes_(num_nodes, false) {
  for (const auto& [from, to] : latency_pairs) {
    auto p = std::make_unique<Pair>();
    p->from = from;
    p->to = to;
    pairs_.push_back(std::move(p));
    lineage_nodes_[from] = lineage_nodes_[to] = enabled;
  }
}

void Profiler::record_firing(int node, int64_t start_wall_ns, int64_t end_wall_ns, int64_t queue_wait_ns,
                             int64_t arrival_wall_ns, bool error) {
  PerNode& n = nodes_[node];
  {
    std::lock_guard<std::mutex> lock(n.mu);
    ++n.profile.invocations;
    if (error) ++n.profile.errors;
    if (!enabled_) return;
    n.profile.compute_ns.record(end_wall_ns - start_wall_ns);
    n.profile.queue_wait_ns.record(queue_wait_ns);
  }
  if (!keep_trace_) return;
  std::lock_guard<std::mutex> lock(trace_mu_);
  if (trace_.size() + 2 > max_trace_events_) {
    trace_dropped_ += 2;
    return;
  }
  if (arrival_wall_ns < start_wall_ns) trace_.push_back({node, true, arrival_wall_ns, start_wall_ns - arrival_wall_ns});
  trace_.push_back({node, false, start_wall_ns, end_wall_ns - start_wall_ns});
}

void Profiler::record_emission(int node, int64_t lineage_ns, int64_t t_ns) {
  constexpr size_t kMaxOpen = 4096;  // lineages awaiting their `to` emission
  for (auto& p : pairs_) {
    if (p->from != node && p->to != node) continue;
    std::lock_guard<std::mutex> lock(p->mu);
    if (p->from == node) {
      p->sent_at.emplace(lineage_ns, t_ns);
      while (p->sent_at.size() > kMaxOpen) p->sent_at.erase(p->sent_at.begin());
    }
    if (p->to == node) {
      auto it = p->sent_at.find(lineage_ns);
      if (it != p->sent_at.end()) {
        p->latency_ns.record(t_ns - it->second);
        p->sent_at.erase(it);  // the first packet that derives from it counts
      }
    }
  }
}

Profiler::Summary Profiler::node_summary(int node) const {
  const PerNode& n = nodes_[node];
  std::lock_guard<std::mutex> lock(n.mu);
  return {n.profile.invocations, n.profile.errors, n.profile.compute_ns.quantile(0.5), n.profile.compute_ns.quantile(0.99)};
}

std::vector<std::pair<std::pair<int, int>, Profiler::Summary>> Profiler::latency_summaries() const {
  std::vector<std::pair<std::pair<int, int>, Summary>> out;
  for (const auto& p : pairs_) {
    std::lock_guard<std::mutex> lock(p->mu);
    out.push_back({{p->from, p->to}, {p->latency_ns.count(), 0, p->latency_ns.quantile(0.5), p->latency_ns.quantile(0.99)}});
  }
  return out;
}

std::vector<Profiler::LatencyResult> Profiler::latencies() const {
  std::vector<LatencyResult> out;
  for (const auto& p : pairs_) out.push_back({p->from, p->to, p->latency_ns});
  return out;
}

}  // namespace pushflow::runtime
