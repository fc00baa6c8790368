#pragma once
// The base of the ROS source plugins (ros_image_source, ros_pose_source): a source node whose ROS callbacks run on
// its own ros::CallbackQueue, polled at every tick.
//
//   open():    acquire_session(), then subscribe() each topic (subscription.h)
//   process(): take_arrived(ctx) runs the callbacks of what arrived since the last tick, which convert each message
//              and keep it; the node emits what they kept, stamped with the message's ROS stamp mapped to graph time
//              (source_graph_ns), then schedule_next_poll(ctx)
//   close():   close_subscriptions(ctx) (metrics), release_session()
//
// A source is thin: it turns a message into a port value and nothing else. Timestamp order (the executor drops a
// packet older than the last on its port and counts it), ages, alignment and velocities are the runtime's or
// other nodes' work. Use the WALL clock: on the SIM clock graph time does not follow ROS time.

#include <ros_bridge/bridge_node.h>
#include <ros_bridge/subscription.h>

#include <ros/callback_queue.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::ros_bridge {

class SourceNode : public BridgeNode {
 protected:
  SourceNode();  // declares the node a source, and poll_period_s

  // Subscribes `subscription` to `topic` (open() only, after acquire_session()).
  Status subscribe(Context& ctx, Subscription* subscription, Subscription::Topic topic,
                   Subscription::Handler on_message);
  // Runs the callbacks of the messages that arrived (on this thread, now).
  void take_arrived(ProcessContext& ctx);
  // The graph stamp of a message's ROS stamp; false (and rejected on `subscription`) before the graph's start.
  bool source_graph_ns(Subscription& subscription, int64_t ros_ns, int64_t* graph_ns) {
    return subscription.to_graph_ns(ros_ns, graph_start_ros_ns_, graph_ns);
  }
  void schedule_next_poll(ProcessContext& ctx);
  void close_subscriptions(Context& ctx);

 private:
  double poll_period_s_ = 0.002;
  std::unique_ptr<ros::CallbackQueue> queue_;
  std::vector<Subscription*> subscriptions_;
  int64_t graph_start_ros_ns_ = 0;
};

}  // namespace pushflow::ros_bridge
