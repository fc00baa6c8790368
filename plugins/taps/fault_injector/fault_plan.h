#pragma once
// What happens to one packet on a faulty edge: the fault settings (FaultSettings, with the named presets the soak
// sweeps over), a seeded random stream, and FaultPlan, which draws each packet's fate from them. No ports here:
// the node (fault_injector_node.h) applies the fates to the packets of whichever message type it carries.

#include <pushflow/status.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::fault_injector {

// How a delay is applied. kHold keeps the packet's stamp and emits it at the node's first firing at or after the
// due time (a late arrival; the node fires when packets arrive, so the delay is rounded up to the stream's next
// packet). kStamp emits at once with the stamp moved later (a sensor whose clock runs late).
enum class DelayMode { kHold, kStamp };

struct FaultSettings {
  double drop_probability = 0.0;        // each packet dropped with this probability
  double burst_rate_hz = 0.0;           // bursts of drops start at this mean rate (per second of stream time)
  double burst_s = 0.0;                 // every packet of the next burst_s is dropped once a burst starts, s
  double delay_s = 0.0;                 // fixed delay of every packet, s
  double jitter_s = 0.0;                // plus a delay drawn uniformly in [0, jitter_s], s
  DelayMode delay_mode = DelayMode::kHold;
  double duplicate_probability = 0.0;   // the packet is emitted twice, same stamp
  double reorder_probability = 0.0;     // the packet is emitted after the next one (its stamp then goes backwards)
  double backwards_probability = 0.0;   // the packet's stamp is moved back by backwards_s
  double backwards_s = 0.05;            // s
  double black_frame_probability = 0.0;  // images: every pixel 0
  double noise_block_probability = 0.0;  // images: noise_blocks squares of uniform noise
  int noise_blocks = 4;
  double noise_block_size_ratio = 0.2;   // side of a square, as a fraction of the image's shorter side
  double nan_probability = 0.0;          // poses: one coordinate or quaternion component becomes NaN
  double non_unit_quaternion_probability = 0.0;  // poses: the quaternion is scaled to a length of 0.5..0.83 or 1.2..2

  Status validate() const;
};

// The presets of the `fault` parameter; "custom" (the individual parameters) is not among them.
const std::vector<std::string>& preset_names();
// The settings of a preset; false when `name` is none.
bool preset_settings(const std::string& name, FaultSettings* settings);

// splitmix64: the same stream on every platform and standard library.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next();
  double uniform();  // [0, 1)
  bool chance(double p) { return uniform() < p; }

 private:
  uint64_t state_;
};

// What the content of a packet suffers (images and poses only).
enum class Corruption { kNone, kBlackFrame, kNoiseBlocks, kNanPose, kNonUnitQuaternion };
enum class ContentKind { kImage, kPose, kOther };

struct PacketFate {
  enum class Drop { kNone, kRandom, kBurst } drop = Drop::kNone;
  Corruption corruption = Corruption::kNone;
  int64_t stamp_shift_ns = 0;  // backwards (< 0) and kStamp delays (> 0)
  int64_t hold_ns = 0;         // kHold delays: emit this long after arrival
  bool reorder = false;
  bool duplicate = false;
};

// Why packets were dropped or changed, one counter per fault kind; recorded as run metrics at close.
struct FaultCounters {
  int64_t received = 0, emitted = 0;
  int64_t dropped_random = 0, dropped_burst = 0;
  int64_t delayed = 0, duplicated = 0, reordered = 0, stamp_backwards = 0;
  int64_t black_frames = 0, noise_block_frames = 0, nan_poses = 0, non_unit_quaternions = 0;
  // Emitted with a stamp older than the port's previous one: the runtime refuses each (stamp_decreased on every
  // edge from the port), so these are the packets the consumers never see.
  int64_t emitted_out_of_order = 0;
  int64_t held_at_close = 0;  // delayed or reordered packets still held when the graph stopped
};

// (metric name, value) for every counter, in a fixed order.
std::vector<std::pair<std::string, int64_t>> counter_metrics(const FaultCounters& c);

class FaultPlan {
 public:
  FaultPlan(const FaultSettings& settings, uint64_t seed) : s_(settings), rng_(seed) {}

  // Draws the fate of the packet stamped `stamp_ns` and counts it (received, drops, delays, corruptions...).
  // Stamps must arrive in order (the runtime guarantees it on every edge).
  PacketFate next(int64_t stamp_ns, ContentKind kind);

  Rng& rng() { return rng_; }
  FaultCounters& counters() { return counters_; }
  const FaultCounters& counters() const { return counters_; }

 private:
  FaultSettings s_;
  Rng rng_;
  FaultCounters counters_;
  bool have_previous_ = false;
  int64_t previous_stamp_ns_ = 0;
  int64_t burst_end_ns_ = INT64_MIN;
};

}  // namespace pushflow::fault_injector
