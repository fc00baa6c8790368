#pragma once
// The base of the ROS source plugins (ros_image_source, ros_pose_source, ros_odometry_source): a source node whose ROS
// callbacks run on its own ros::CallbackQueue, polled at every tick.
//
//   open():    acquire_session(), then subscribe() each topic (subscription.h)
//   process(): PF_RETURN_IF_ERROR(take_arrived(ctx)) runs the callbacks of what arrived since the last tick, which
//              convert each message and keep it; the node emits what they kept, stamped with the message's ROS stamp
//              mapped to graph time (source_graph_ns), then schedule_next_poll(ctx)
//   close():   close_subscriptions(ctx) (metrics), release_session()
//
// A source is thin: it turns a message into a port value and nothing else. Timestamp order (the executor drops a
// packet older than the last on its port and counts it), ages, alignment and velocities are the runtime's or
// other nodes' work. Use the WALL clock: on the SIM clock graph time does not follow ROS time.
//
// A topic that stays silent is never a silent stand-still. Every silence_warn_s of graph time the source warns,
// naming each of its topics that has sent nothing for that long (nothing yet since the first tick, or nothing since
// its last message); once one has sent nothing for silence_timeout_s, take_arrived() returns an error naming it and
// the node asks the graph to stop, so `pushflow run` ends with a non-zero exit.

#include <ros_bridge/bridge_node.h>
#include <ros_bridge/subscription.h>

#include <ros/callback_queue.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushflow::ros_bridge {

class SourceNode : public BridgeNode {
 protected:
  SourceNode();  // declares the node a source, and poll_period_s

  // Subscribes `subscription` to `topic` (open() only, after acquire_session()).
  Status subscribe(Context& ctx, Subscription* subscription, Subscription::Topic topic,
                   Subscription::Handler on_message);
  // Runs the callbacks of the messages that arrived (on this thread, now), then watches for silent topics: an error
  // once one has been silent for silence_timeout_s.
  Status take_arrived(ProcessContext& ctx);
  // The graph stamp of a message's ROS stamp; false (and rejected on `subscription`) before the graph's start, and
  // while simulated ROS time has not started (ros_session.h, "Clocks").
  bool source_graph_ns(Subscription& subscription, int64_t ros_ns, int64_t* graph_ns);
  void schedule_next_poll(ProcessContext& ctx);
  void close_subscriptions(Context& ctx);

 private:
  // What watch_silence() keeps of one subscription.
  struct Heard {
    Subscription* subscription;
    int64_t received = 0;      // its count at the last tick
    int64_t last_heard_ns = 0;  // graph time of the tick that saw its count grow (or of the first tick)
    bool heard_any = false;
  };
  Status watch_silence(ProcessContext& ctx);

  double poll_period_s_ = 0.002;
  double silence_warn_s_ = 2.0, silence_timeout_s_ = 30.0;
  std::unique_ptr<ros::CallbackQueue> queue_;
  std::vector<Heard> subscriptions_;
  std::optional<int64_t> last_warning_ns_;
  bool first_tick_done_ = false;
  std::optional<int64_t> graph_start_ros_ns_;
};

}  // namespace pushflow::ros_bridge
