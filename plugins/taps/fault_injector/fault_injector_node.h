#pragma once
// fault_injector: sits on one edge and breaks its stream the way real links break: drops (random and in bursts),
// delays with jitter, duplicates, reorders, stamps that go backwards, and, for images and poses, corrupted content
// (black frames, blocks of noise; NaN and non-unit quaternions). Everything is drawn from ctx.seed(), so a graph and
// seed give the same faults every run, and every packet it drops or changes is counted by reason (run metrics at
// close: received, emitted, dropped_random, dropped_burst, delayed, duplicated, reordered, stamp_backwards,
// black_frames, noise_block_frames, nan_poses, non_unit_quaternions, emitted_out_of_order, held_at_close).
//
//   producer.port --> image | pose | robot_state | ... (the input of its type) --> [fault_injector]
//                                                                                     --> image_out | pose_out | ...
//
// Ports are typed, so the validator checks both wires of the edge: there is one input and one output per message
// type (image -> image_out, pose -> pose_out, ...), and a node carries the one pair its graph connects (a firing
// with packets on two inputs is an error). Each input is EXACT: every packet fires the node.
//
// Delays (delay_mode "hold", the default) keep the packet's stamp and emit it at the node's first firing at or after
// its due time, on the SIM clock as on the WALL clock: a non-source node fires only when a packet arrives, so a delay
// is rounded up to the arrival of the stream's next packet. "stamp" instead emits at once with the stamp moved later.
// A reordered packet is emitted after the next one; a packet emitted with a stamp older than the port's previous one
// (reordering, jitter, backwards stamps) is refused by the runtime and counted as stamp_decreased on each edge from
// the port: emitted_out_of_order counts these, so the two figures can be checked against each other.
//
// Example config (pose faults on the motion-capture edge of graphs/push_mocap.pbtxt):
//   node { name: "fault" plugin: "fault_injector" param { key: "fault" value: "nan_pose" }
//          input { port: "pose" from: "world.object_pose_gt" } }
//   node { name: "estimator" input { port: "object_pose" from: "fault.pose_out" } }

#include "fault_plan.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace pushflow::fault_injector {

// One input/output pair of one message type, with the packets it holds back (delays, reordering).
template <class T>
struct Lane {
  struct Held {
    int64_t due_ns;
    uint64_t order;  // arrival order, for packets due at the same time
    int64_t stamp_ns;
    T value;
  };
  InputPort<T> in;
  OutputPort<T> out;
  std::vector<Held> held;           // delayed (kHold)
  std::optional<Held> swapped;      // reordered: emitted after the next packet
  std::optional<int64_t> last_emitted_ns;
};

class FaultInjectorNode : public Node {
 public:
  struct Options {
    std::string fault = "custom";  // a preset, or "custom": the parameters below
    FaultSettings custom;
  };

  FaultInjectorNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  const FaultSettings& settings() const { return settings_; }

 private:
  template <class T>
  void declare_lane(Lane<T>& lane, const std::string& name, const std::string& what);
  template <class T>
  void handle(ProcessContext& ctx, Lane<T>& lane, const T& packet, int64_t stamp_ns);
  template <class T>
  void release_due(ProcessContext& ctx, Lane<T>& lane);
  template <class T>
  void send(ProcessContext& ctx, Lane<T>& lane, const T& value, int64_t stamp_ns);
  template <class T>
  T corrupt(const T& packet, Corruption corruption);

  Options options_;
  FaultSettings settings_;
  std::optional<FaultPlan> plan_;
  uint64_t arrivals_ = 0;
  std::tuple<Lane<ImageFrame>, Lane<msg::Pose>, Lane<msg::RobotState>, Lane<msg::ObjectState>, Lane<msg::PushState>,
             Lane<msg::Control>, Lane<msg::Correspondences>, Lane<RoiFrame>, Lane<msg::CameraInfo>,
             Lane<msg::Scalar>, Lane<msg::EpisodeEvent>>
      lanes_;
};

}  // namespace pushflow::fault_injector
