#include "fault_plan.h"

#include <cmath>
#include <map>

namespace pushflow::fault_injector {
namespace {

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

bool probability(double p) { return p >= 0.0 && p <= 1.0; }

const std::map<std::string, FaultSettings>& presets() {
  static const std::map<std::string, FaultSettings> table = [] {
    std::map<std::string, FaultSettings> t;
    FaultSettings s;
    t["none"] = s;
    s = {}; s.drop_probability = 0.3; t["drop"] = s;
    s = {}; s.burst_rate_hz = 0.3; s.burst_s = 0.8; t["burst"] = s;
    s = {}; s.delay_s = 0.1; s.jitter_s = 0.1; t["delay"] = s;
    s = {}; s.delay_s = 0.1; s.jitter_s = 0.1; s.delay_mode = DelayMode::kStamp; t["delay_stamp"] = s;
    s = {}; s.duplicate_probability = 0.3; t["duplicate"] = s;
    s = {}; s.reorder_probability = 0.2; t["reorder"] = s;
    s = {}; s.backwards_probability = 0.1; s.backwards_s = 0.05; t["backwards"] = s;
    s = {}; s.black_frame_probability = 0.2; t["black_frames"] = s;
    s = {}; s.noise_block_probability = 0.5; t["noise_blocks"] = s;
    s = {}; s.nan_probability = 0.1; t["nan_pose"] = s;
    s = {}; s.non_unit_quaternion_probability = 0.1; t["non_unit_quaternion"] = s;
    s = {};
    s.drop_probability = 0.05;
    s.burst_rate_hz = 0.1;
    s.burst_s = 0.5;
    s.delay_s = 0.02;
    s.jitter_s = 0.04;
    s.duplicate_probability = 0.05;
    s.reorder_probability = 0.05;
    s.backwards_probability = 0.02;
    s.black_frame_probability = 0.05;
    s.noise_block_probability = 0.1;
    s.nan_probability = 0.02;
    s.non_unit_quaternion_probability = 0.02;
    t["mix"] = s;
    return t;
  }();
  return table;
}

}  // namespace

Status FaultSettings::validate() const {
  for (const auto& [name, p] : {std::pair{"drop_probability", drop_probability},
                                {"duplicate_probability", duplicate_probability},
                                {"reorder_probability", reorder_probability},
                                {"backwards_probability", backwards_probability},
                                {"black_frame_probability", black_frame_probability},
                                {"noise_block_probability", noise_block_probability},
                                {"nan_probability", nan_probability},
                                {"non_unit_quaternion_probability", non_unit_quaternion_probability}})
    PF_CHECK(probability(p)) << "parameter '" << name << "' must be a probability in [0, 1], got " << p;
  PF_CHECK(burst_rate_hz >= 0 && burst_s >= 0) << "parameters 'burst_rate_hz' and 'burst_s' must not be negative";
  PF_CHECK(burst_rate_hz == 0 || burst_s > 0)
      << "parameter 'burst_rate_hz' is " << burst_rate_hz << " but 'burst_s' is 0: bursts would drop nothing";
  PF_CHECK(delay_s >= 0 && jitter_s >= 0 && backwards_s >= 0)
      << "parameters 'delay_s', 'jitter_s' and 'backwards_s' must not be negative";
  PF_CHECK(noise_blocks >= 1 && noise_block_size_ratio > 0 && noise_block_size_ratio <= 1)
      << "parameters 'noise_blocks' (>= 1) and 'noise_block_size_ratio' (0, 1] are out of range";
  return Status::Ok();
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, settings] : presets()) n.push_back(name);
    return n;
  }();
  return names;
}

bool preset_settings(const std::string& name, FaultSettings* settings) {
  const auto it = presets().find(name);
  if (it == presets().end()) return false;
  *settings = it->second;
  return true;
}

uint64_t Rng::next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::vector<std::pair<std::string, int64_t>> counter_metrics(const FaultCounters& c) {
  return {{"received", c.received},
          {"emitted", c.emitted},
          {"dropped_random", c.dropped_random},
          {"dropped_burst", c.dropped_burst},
          {"delayed", c.delayed},
          {"duplicated", c.duplicated},
          {"reordered", c.reordered},
          {"stamp_backwards", c.stamp_backwards},
          {"black_frames", c.black_frames},
          {"noise_block_frames", c.noise_block_frames},
          {"nan_poses", c.nan_poses},
          {"non_unit_quaternions", c.non_unit_quaternions},
          {"emitted_out_of_order", c.emitted_out_of_order},
          {"held_at_close", c.held_at_close}};
}

PacketFate FaultPlan::next(int64_t stamp_ns, ContentKind kind) {
  ++counters_.received;
  // Every draw is made for every packet, whatever the outcome, so that one fault's setting does not shift the
  // random stream of the others.
  const double dt_s = have_previous_ ? 1e-9 * static_cast<double>(stamp_ns - previous_stamp_ns_) : 0.0;
  have_previous_ = true;
  previous_stamp_ns_ = stamp_ns;
  const double u_burst = rng_.uniform(), u_drop = rng_.uniform(), u_content = rng_.uniform(),
               u_backwards = rng_.uniform(), u_jitter = rng_.uniform(), u_reorder = rng_.uniform(),
               u_duplicate = rng_.uniform();

  PacketFate fate;
  if (stamp_ns < burst_end_ns_) {
    fate.drop = PacketFate::Drop::kBurst;
  } else if (s_.burst_rate_hz > 0 && u_burst < 1.0 - std::exp(-s_.burst_rate_hz * dt_s)) {
    burst_end_ns_ = stamp_ns + to_ns(s_.burst_s);
    fate.drop = PacketFate::Drop::kBurst;
  } else if (u_drop < s_.drop_probability) {
    fate.drop = PacketFate::Drop::kRandom;
  }
  if (fate.drop == PacketFate::Drop::kBurst) ++counters_.dropped_burst;
  if (fate.drop == PacketFate::Drop::kRandom) ++counters_.dropped_random;
  if (fate.drop != PacketFate::Drop::kNone) return fate;

  // At most one corruption per packet: u_content is split between the kinds that apply.
  if (kind == ContentKind::kImage) {
    if (u_content < s_.black_frame_probability) fate.corruption = Corruption::kBlackFrame;
    else if (u_content < s_.black_frame_probability + s_.noise_block_probability)
      fate.corruption = Corruption::kNoiseBlocks;
  } else if (kind == ContentKind::kPose) {
    if (u_content < s_.nan_probability) fate.corruption = Corruption::kNanPose;
    else if (u_content < s_.nan_probability + s_.non_unit_quaternion_probability)
      fate.corruption = Corruption::kNonUnitQuaternion;
  }
  switch (fate.corruption) {
    case Corruption::kBlackFrame: ++counters_.black_frames; break;
    case Corruption::kNoiseBlocks: ++counters_.noise_block_frames; break;
    case Corruption::kNanPose: ++counters_.nan_poses; break;
    case Corruption::kNonUnitQuaternion: ++counters_.non_unit_quaternions; break;
    case Corruption::kNone: break;
  }

  if (u_backwards < s_.backwards_probability) {
    fate.stamp_shift_ns -= to_ns(s_.backwards_s);
    ++counters_.stamp_backwards;
  }
  const int64_t delay_ns = to_ns(s_.delay_s + u_jitter * s_.jitter_s);
  if (delay_ns > 0) {
    ++counters_.delayed;
    if (s_.delay_mode == DelayMode::kHold) fate.hold_ns = delay_ns;
    else fate.stamp_shift_ns += delay_ns;
  }
  fate.reorder = u_reorder < s_.reorder_probability;
  if (fate.reorder) ++counters_.reordered;
  fate.duplicate = u_duplicate < s_.duplicate_probability;
  if (fate.duplicate) ++counters_.duplicated;
  return fate;
}

}  // namespace pushflow::fault_injector
