#pragma once
// Latency profiling: per-node compute and queue-wait histograms, end-to-end latency along timestamp lineage, and a
// Chrome trace-event log. The executor calls it; plugins never do.

#include <pushflow/graph.pb.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace pushflow::runtime {

// Log-linear histogram of non-negative nanosecond values: 16 sub-buckets per power of two (about 4% resolution),
// exact count, sum, min and max. Recording is O(1) and allocation-free.
class Histogram {
 public:
  void record(int64_t value_ns);
  uint64_t count() const { return count_; }
  int64_t min() const { return count_ ? min_ : 0; }
  int64_t max() const { return max_; }
  double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  // Value at quantile q in [0, 1] (upper edge of its bucket, clamped to max).
  int64_t quantile(double q) const;

 private:
  static constexpr int kSubBits = 4;
  static constexpr int kBuckets = (64 - kSubBits) << kSubBits;
  static int bucket_of(uint64_t v);
  static uint64_t bucket_upper(int b);

  std::array<uint64_t, kBuckets> buckets_{};
  uint64_t count_ = 0;
  int64_t sum_ = 0;
  int64_t min_ = INT64_MAX;
  int64_t max_ = 0;
};

struct NodeProfile {
  uint64_t invocations = 0;
  uint64_t errors = 0;
  Histogram compute_ns;     // wall time inside process()
  Histogram queue_wait_ns;  // graph time from the oldest consumed packet's arrival to the firing
};

struct TraceEvent {
  int node;
  bool queue_wait;  // else compute
  int64_t start_wall_ns;
  int64_t duration_ns;
};

class Profiler {
 public:
  Profiler(int num_nodes, const std::vector<std::pair<int, int>>& latency_pairs, bool enabled, bool keep_trace,
           uint32_t max_trace_events);

  bool enabled() const { return enabled_; }
  void record_firing(int node, int64_t start_wall_ns, int64_t end_wall_ns, int64_t queue_wait_ns,
                     int64_t arrival_wall_ns, bool error);
  // A packet left `node` at graph time t with the given lineage.
  void record_emission(int node, int64_t lineage_ns, int64_t t_ns);
  // True when the node takes part in a latency pair (so the executor can skip the call otherwise).
  bool tracks_lineage(int node) const { return lineage_nodes_[node]; }

  const NodeProfile& node(int i) const { return nodes_[i].profile; }
  struct LatencyResult {
    int from, to;
    Histogram latency_ns;
  };
  std::vector<LatencyResult> latencies() const;
  // While the graph runs (under the locks the recording takes): a node's counts and compute percentiles, and each
  // latency pair's.
  struct Summary {
    uint64_t count = 0, errors = 0;
    int64_t p50_ns = 0, p99_ns = 0;
  };
  Summary node_summary(int node) const;
  std::vector<std::pair<std::pair<int, int>, Summary>> latency_summaries() const;
  const std::vector<TraceEvent>& trace() const { return trace_; }
  uint64_t trace_events_dropped() const { return trace_dropped_; }

 private:
  struct PerNode {
    mutable std::mutex mu;
    NodeProfile profile;
  };
  struct Pair {
    int from, to;
    mutable std::mutex mu;
    std::map<int64_t, int64_t> sent_at;  // lineage -> graph time it left `from` (bounded)
    Histogram latency_ns;
  };

  bool enabled_;
  bool keep_trace_;
  uint32_t max_trace_events_;
  std::vector<PerNode> nodes_;
  std::vector<bool> lineage_nodes_;
  std::vector<std::unique_ptr<Pair>> pairs_;
  std::mutex trace_mu_;
  std::vector<TraceEvent> trace_;
  uint64_t trace_dropped_ = 0;
};

}  // namespace pushflow::runtime
