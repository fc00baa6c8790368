#pragma once
// The base of the ROS bridge plugins (ros_image_source, ros_pose_source, ros_*_publisher): the parameters every one
// of them has, and the process's ROS session (ros_session.h) they share.
//
// Parameters, declared before the node's own: master_uri and master_timeout_s (which master, and how long open()
// waits for it), queue_size (roscpp's queue per topic). A node calls acquire_session() in open() and
// release_session() in close().
//
// Stamps (ros_session.h, "Clocks"): graph_start_ros_ns(ctx) is the ROS time at graph time 0, fixed by the first
// bridge node of the graph that asks, so   ROS stamp = graph stamp + graph_start_ros_ns(ctx) (ros_stamp_ns); none
// while simulated ROS time (/use_sim_time) has not started.

#include <ros_bridge/pose_message.h>
#include <ros_bridge/ros_session.h>

#include <pushflow/node.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace pushflow::ros_bridge {

class BridgeNode : public Node {
 protected:
  BridgeNode();

  // Joins the process's ROS session; an error naming the master when none answers within master_timeout_s.
  Status acquire_session();
  void release_session() { session_.reset(); }
  // Only between acquire_session() and release_session().
  RosSession& session() { return *session_; }
  uint32_t queue_size() const { return static_cast<uint32_t>(queue_size_); }
  std::optional<int64_t> graph_start_ros_ns(const Context& ctx) { return session_->graph_start_ros_ns(ctx.now_ns()); }
  // The ROS stamp of a graph stamp; error while simulated ROS time has not started (nothing published /clock yet).
  Status ros_stamp_ns(const Context& ctx, int64_t graph_ns, int64_t* ros_ns);
  // The parameter `message` that picks the ROS message of a pose topic (pose_message.h); `doc` says the rest.
  void bind_pose_message(PoseMessage* field, const std::string& doc);

 private:
  SessionOptions session_options_;
  int64_t queue_size_ = 10;
  std::shared_ptr<RosSession> session_;
};

}  // namespace pushflow::ros_bridge
