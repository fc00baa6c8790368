#include "fault_injector_node.h"

#include "content_faults.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <type_traits>

namespace pushflow::fault_injector {
namespace {

template <class T>
constexpr ContentKind content_kind() {
  if constexpr (std::is_same_v<T, ImageFrame>) return ContentKind::kImage;
  else if constexpr (std::is_same_v<T, msg::Pose>) return ContentKind::kPose;
  else return ContentKind::kOther;
}

std::vector<std::string> fault_choices() {
  std::vector<std::string> c = {"custom"};
  for (const std::string& p : preset_names()) c.push_back(p);
  return c;
}

}  // namespace

template <class T>
void FaultInjectorNode::declare_lane(Lane<T>& lane, const std::string& name, const std::string& what) {
  lane.in = declare_input<T>(name, what + " to break (connect one input per node)", InputWiring::exact().optional());
  lane.out = declare_output<T>(name + "_out", "the " + name + " stream after the faults");
}

FaultInjectorNode::FaultInjectorNode() {
  auto& [image, pose, robot_state, object_state, push_state, control, correspondences, roi, camera_info, scalar,
         episode] = lanes_;
  declare_lane(image, "image", "camera images (black frames and noise blocks apply)");
  declare_lane(pose, "pose", "poses (NaN and non-unit quaternions apply)");
  declare_lane(robot_state, "robot_state", "robot states");
  declare_lane(object_state, "object_state", "object states");
  declare_lane(push_state, "push_state", "pushing states");
  declare_lane(control, "control", "velocity commands");
  declare_lane(correspondences, "correspondences", "2D-3D correspondences");
  declare_lane(roi, "roi", "regions of interest");
  declare_lane(camera_info, "camera_info", "camera infos");
  declare_lane(scalar, "scalar", "scalars");
  declare_lane(episode, "episode", "episode events");

  FaultSettings& s = options_.custom;
  bind_choice("fault", &options_.fault, fault_choices(),
              "a preset (plugins/taps/fault_injector/README.md lists their settings), or custom: the parameters below; a "
              "preset replaces them all");
  bind_param("drop_probability", &s.drop_probability, "each packet is dropped with this probability", {0, 1});
  bind_param("burst_rate_hz", &s.burst_rate_hz, "bursts of drops start at this mean rate, per second of stream time",
             {0, 1000});
  bind_param("burst_s", &s.burst_s, "a burst drops every packet for this long, s", {0, 3600});
  bind_param("delay_s", &s.delay_s, "every packet is delayed by this, s", {0, 60});
  bind_param("jitter_s", &s.jitter_s, "plus a delay drawn uniformly in [0, jitter_s], s", {0, 60});
  bind_choice("delay_mode", &s.delay_mode, {{"hold", DelayMode::kHold}, {"stamp", DelayMode::kStamp}},
              "hold: stamp kept, emitted at the first firing at or after the due time; stamp: emitted at once, "
              "stamped later by the delay");
  bind_param("duplicate_probability", &s.duplicate_probability, "the packet is emitted twice with the same stamp",
             {0, 1});
  bind_param("reorder_probability", &s.reorder_probability, "the packet is emitted after the next one", {0, 1});
  bind_param("backwards_probability", &s.backwards_probability, "the packet's stamp is moved back by backwards_s",
             {0, 1});
  bind_param("backwards_s", &s.backwards_s, "how far a stamp goes back, s", {0, 60});
  bind_param("black_frame_probability", &s.black_frame_probability, "images: every pixel set to 0", {0, 1});
  bind_param("noise_block_probability", &s.noise_block_probability, "images: noise_blocks squares of uniform noise",
             {0, 1});
  bind_param("noise_blocks", &s.noise_blocks, "squares of noise per corrupted image", {1, 1000});
  bind_param("noise_block_size_ratio", &s.noise_block_size_ratio,
             "side of a noise square, as a fraction of the image's shorter side", {0.01, 1});
  bind_param("nan_probability", &s.nan_probability, "poses: one coordinate or quaternion component becomes NaN",
             {0, 1});
  bind_param("non_unit_quaternion_probability", &s.non_unit_quaternion_probability,
             "poses: the quaternion is scaled to a length of 0.5..0.83 or 1.2..2", {0, 1});
}

Status FaultInjectorNode::open(Context& ctx) {
  settings_ = options_.custom;
  if (options_.fault != "custom") {
    PF_CHECK(preset_settings(options_.fault, &settings_)) << "parameter 'fault': no preset '" << options_.fault << "'";
    ctx.log().info("fault preset '{}' (its settings replace the individual parameters)", options_.fault);
  }
  PF_RETURN_IF_ERROR(settings_.validate());
  plan_.emplace(settings_, ctx.seed());
  arrivals_ = 0;
  std::apply([](auto&... lane) { ((lane.held.clear(), lane.swapped.reset(), lane.last_emitted_ns.reset()), ...); },
             lanes_);
  return Status::Ok();
}

template <class T>
void FaultInjectorNode::send(ProcessContext& ctx, Lane<T>& lane, const T& value, int64_t stamp_ns) {
  FaultCounters& c = plan_->counters();
  if (lane.last_emitted_ns && stamp_ns < *lane.last_emitted_ns) ++c.emitted_out_of_order;
  else lane.last_emitted_ns = stamp_ns;
  ++c.emitted;
  ctx.emit(lane.out, value, stamp_ns);
}

template <class T>
void FaultInjectorNode::release_due(ProcessContext& ctx, Lane<T>& lane) {
  if (lane.held.empty()) return;
  const int64_t now = ctx.now_ns();
  std::stable_sort(lane.held.begin(), lane.held.end(), [](const auto& a, const auto& b) {
    return a.due_ns != b.due_ns ? a.due_ns < b.due_ns : a.order < b.order;
  });
  size_t n = 0;
  while (n < lane.held.size() && lane.held[n].due_ns <= now) ++n;
  for (size_t i = 0; i < n; ++i) send(ctx, lane, lane.held[i].value, lane.held[i].stamp_ns);
  lane.held.erase(lane.held.begin(), lane.held.begin() + static_cast<std::ptrdiff_t>(n));
}

template <class T>
T FaultInjectorNode::corrupt(const T& packet, Corruption corruption) {
  if constexpr (std::is_same_v<T, ImageFrame>) {
    if (corruption == Corruption::kBlackFrame) return black_frame(packet);
    if (corruption == Corruption::kNoiseBlocks)
      return noise_blocks(packet, settings_.noise_blocks, settings_.noise_block_size_ratio, plan_->rng());
  } else if constexpr (std::is_same_v<T, msg::Pose>) {
    if (corruption == Corruption::kNanPose) return nan_pose(packet, plan_->rng());
    if (corruption == Corruption::kNonUnitQuaternion) return non_unit_quaternion(packet, plan_->rng());
  } else {
    (void)corruption;
  }
  return packet;
}

template <class T>
void FaultInjectorNode::handle(ProcessContext& ctx, Lane<T>& lane, const T& packet, int64_t stamp_ns) {
  release_due(ctx, lane);
  std::optional<typename Lane<T>::Held> previous_swap = std::move(lane.swapped);
  lane.swapped.reset();

  const PacketFate fate = plan_->next(stamp_ns, content_kind<T>());
  if (fate.drop == PacketFate::Drop::kNone) {
    typename Lane<T>::Held h{ctx.now_ns() + fate.hold_ns, arrivals_++,
                             std::max<int64_t>(0, stamp_ns + fate.stamp_shift_ns), corrupt(packet, fate.corruption)};
    const int copies = fate.duplicate ? 2 : 1;
    if (fate.reorder) {
      lane.swapped = h;  // one copy of a duplicated packet is emitted now, the other after the next packet
      if (copies == 2) send(ctx, lane, h.value, h.stamp_ns);
    } else if (fate.hold_ns > 0) {
      for (int k = 0; k < copies; ++k) lane.held.push_back(h);
    } else {
      for (int k = 0; k < copies; ++k) send(ctx, lane, h.value, h.stamp_ns);
    }
  }
  if (previous_swap) send(ctx, lane, previous_swap->value, previous_swap->stamp_ns);
}

Status FaultInjectorNode::process(ProcessContext& ctx) {
  PF_CHECK(plan_.has_value()) << "process() before open()";
  int present = 0;
  std::apply([&](auto&... lane) { ((present += ctx.input(lane.in) != nullptr), ...); }, lanes_);
  PF_CHECK(present == 1) << "fired with packets on " << present
                         << " inputs: one fault_injector carries one edge, so connect only one of its inputs";
  std::apply(
      [&](auto&... lane) {
        ((ctx.input(lane.in) ? handle(ctx, lane, *ctx.input(lane.in), *ctx.input_stamp_ns(lane.in)) : void()), ...);
      },
      lanes_);
  return Status::Ok();
}

Status FaultInjectorNode::close(Context& ctx) {
  if (!plan_) return Status::Ok();
  FaultCounters& c = plan_->counters();
  c.held_at_close = 0;
  std::apply([&](auto&... lane) { ((c.held_at_close += lane.held.size() + (lane.swapped ? 1 : 0)), ...); }, lanes_);
  std::string summary;
  for (const auto& [name, value] : counter_metrics(c)) {
    ctx.record_metric(name, static_cast<double>(value));
    if (value) summary += (summary.empty() ? "" : ", ") + name + " " + std::to_string(value);
  }
  ctx.log().info("{}", summary.empty() ? "no packets" : summary);
  return Status::Ok();
}

}  // namespace pushflow::fault_injector
