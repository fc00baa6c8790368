#pragma once
// The per-node input side of the executor: one bounded queue per input port, and the timestamp policies that decide
// when the node fires and with which packets (see Policy in proto/pushflow/graph.proto).
//
// Not thread-safe: the executor holds the node's lock around every call.

#include <pushflow/graph.pb.h>
#include <pushflow/node.h>
#include <pushflow/runtime/profiler.h>

#include <array>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace pushflow::runtime {

enum class DropReason {
  kOverflowDropOldest,     // queue full, oldest packet dropped
  kOverflowDropNewest,     // queue full, new packet refused
  kUnmatched,              // EXACT: no packet with the same timestamp on the other EXACT inputs
  kOlderThanWaitUntil,     // a driving packet older than the WAIT_UNTIL packet it would have to pair with
  kNoSampleBefore,         // LATEST_BEFORE: the stream starts after the firing time
  kNoMatchWithinTolerance, // NEAREST: nothing within tolerance
  kSuperseded,             // a newer packet made this one useless before it was used
  kStampDecreased,         // the producer broke timestamp order on this stream
  kLeftAtShutdown,         // still queued when the graph stopped
  kRateLimited,            // the node's max_rate_hz skipped this firing
  kCount
};
const char* to_string(DropReason reason);

struct InputStats {
  uint64_t received = 0;
  uint64_t max_depth = 0;
  // How old each packet was when it reached this input: graph time at arrival minus its stamp, i.e. the time from
  // the data's stamp (a sensor's, for a ROS source) to here, transport and the producers' compute included. A packet
  // stamped ahead of its arrival (a prediction) counts as 0.
  Histogram age_ns;
  std::array<uint64_t, static_cast<size_t>(DropReason::kCount)> drops{};
  uint64_t total_drops() const;
};

// The packets one firing uses, by input port (data == null where an input has none).
struct Firing {
  int64_t stamp_ns = 0;
  int64_t lineage_ns = 0;
  int64_t oldest_arrival_ns = 0;       // graph clock: when the oldest consumed packet was queued
  int64_t oldest_arrival_wall_ns = 0;  // the same on the wall clock (for traces)
  std::vector<Packet> inputs;
  std::vector<bool> is_new;            // by input: a packet the previous firing did not see (ProcessContext::is_new)
};

class InputAligner {
 public:
  struct InputConfig {
    std::string name;
    bool connected = false;
    bool required = true;  // an optional LATEST_BEFORE input does not wait for its first sample: it is absent
    graph::Policy policy = graph::EXACT;
    int64_t tolerance_ns = 0;
    bool interpolate = false;
    uint32_t capacity = 16;
    graph::Queue::Overflow overflow = graph::Queue::BLOCK;
    PortType type;
  };

  // min_period_ns > 0: fire at most once per period (by timestamp).
  explicit InputAligner(std::vector<InputConfig> inputs, int64_t min_period_ns = 0);

  // Queues a packet (arrival_ns on the graph clock). Returns false when it was refused (and counted).
  bool push(int input, const Packet& packet, int64_t arrival_ns, int64_t arrival_wall_ns);
  // Counts a packet the executor refused for this input before it reached the queue: received, and dropped for
  // `reason` (e.g. kStampDecreased at the producer's port).
  void refuse(int input, DropReason reason);

  // Non-source nodes: finds the next firing under the policies. Consumes what it uses; may drop packets that can
  // never be used (counted). Returns false while it has to wait for more input.
  bool try_take(Firing* out);
  // Sources: every input's latest arrived packet (sample and hold).
  void take_latest(Firing* out);

  // True when a BLOCK queue is at or over capacity, so its producer must not fire.
  bool blocked(int input) const;
  size_t queued() const;
  // One line per input about what the node is waiting for, for stall reports.
  std::string describe_waiting() const;
  // Counts everything still queued as kLeftAtShutdown and empties the queues.
  void account_leftovers();

  size_t num_inputs() const { return inputs_.size(); }
  const InputConfig& config(int input) const { return inputs_[input].config; }
  const InputStats& stats(int input) const { return inputs_[input].stats; }

 private:
  struct Queued {
    Packet packet;
    int64_t arrival_ns;
    int64_t arrival_wall_ns;
  };
  struct Input {
    InputConfig config;
    std::deque<Queued> queue;
    std::optional<Queued> held;  // LATEST_BEFORE / source: the latest packet consumed
    Packet last_given;           // sampled inputs: the packet the previous firing got (it keeps the payload alive,
                                 // so that no later payload can take its address)
    int64_t last_stamp_ns = INT64_MIN;
    InputStats stats;
  };

  // What each policy stage of try_take() concludes at the candidate firing time t.
  enum class Stage {
    kPass,   // this stage can fire at t (later stages decide the rest)
    kWait,   // more input is needed before anything can fire
    kRetry,  // packets were dropped; start again with a new t
  };
  Stage align_exact(int64_t* t);
  Stage take_merged(int64_t* t);
  Stage limit_rate(int64_t t);
  Stage gate_wait_until(int64_t t);
  Stage sample_latest_before(int64_t t, std::vector<Packet>* sampled);
  Stage match_nearest(int64_t t, std::vector<Packet>* sampled);
  void consume(int64_t t, Firing* out);
  void mark_new(bool source, Firing* out);

  void drop_front(Input& in, DropReason reason);
  void drop_driver_heads(DropReason reason);
  void count(Input& in, DropReason reason) { ++in.stats.drops[static_cast<size_t>(reason)]; }

  std::vector<Input> inputs_;
  std::vector<int> drivers_, wait_until_, latest_before_, nearest_;
  std::vector<int> merged_;  // ANY inputs
  int merged_head_ = -1;     // the ANY input the firing being aligned consumes; -1: none
  int64_t min_period_ns_;
  int64_t last_fired_ns_ = INT64_MIN;
};

}  // namespace pushflow::runtime
