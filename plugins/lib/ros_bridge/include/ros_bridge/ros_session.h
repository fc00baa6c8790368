#pragma once
// The process's ROS 1 node, shared by every ROS bridge node of a graph (ros_*_source, ros_*_publisher: bridge_node.h).
//
// roscpp has one node per process: ros::init once, one connection to the master. RosSession counts its users: the
// first acquire() initialises roscpp and waits for the master, the last release (its shared_ptr dropped) shuts it
// down, so a process that runs several graphs one after the other (`pushflow run --trials`) starts afresh each time.
//
// - ros::init gets ros::init_options::NoSigintHandler (pushflow keeps its own SIGINT handling), AnonymousName (two
//   pushflow processes on one master do not evict each other) and NoRosout (logs stay in pushflow's logger).
// - The master is `master_uri` when given, else $ROS_MASTER_URI. roscpp aborts the process when neither is set,
//   so that case is an error here. A master that does not answer within `timeout_s` is an error naming its URI:
//   ros::master::check() polls it until a deadline, and roscpp's own master calls give up after the same time
//   (ros::master::setRetryTimeout) instead of waiting forever.
//
// Clocks. On pushflow's WALL clock, graph time is steady-clock time since the run started (after every node's
// open(), framework/src/runtime/executor_wall_loop.cpp). ROS stamps are ros::Time, the system clock in ns since
// 1970. The session fixes one offset for the whole graph, the ROS time at graph time 0:
//     graph_ns = ros_ns - graph_start_ros_ns      ros_ns = graph_ns + graph_start_ros_ns
// taken by the first node that asks (at its first process(), as ros::Time::now() - ctx.now_ns()), so every bridge
// node of a graph maps stamps with the same offset. Two processes on one machine (or machines whose clocks are
// synchronised) then agree on every stamp to the clocks' agreement.
// Simulated ROS time (/use_sim_time true, a bag played with `rosbag play --clock`) is 0 until the first /clock
// message: the offset is fixed at the first call after the clock has started, so a bag started after the graph has
// its stamps mapped onto the graph time at which it plays. Until then there is no offset (nullopt).

#include <pushflow/status.h>

#include <ros/node_handle.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace pushflow::ros_bridge {

struct SessionOptions {
  std::string master_uri;     // empty: $ROS_MASTER_URI
  double master_timeout_s = 5.0;  // how long acquire() waits for the master
  std::string node_name = "pushflow";  // the ROS node name (made unique by roscpp: AnonymousName)
};

class RosSession {
 public:
  // The process's session; starts roscpp and waits for the master when there is none. A session already running
  // is shared as it is: its master URI must be the same (an error otherwise).
  static Status acquire(const SessionOptions& options, std::shared_ptr<RosSession>* out);
  ~RosSession();
  RosSession(const RosSession&) = delete;
  RosSession& operator=(const RosSession&) = delete;

  ros::NodeHandle& handle() { return *handle_; }
  const std::string& master_uri() const { return master_uri_; }

  // The ROS time (ns since 1970) at graph time 0, fixed by the first call at which ROS time runs:
  // ros::Time::now() - graph_now_ns; nullopt while simulated ROS time has not started.
  std::optional<int64_t> graph_start_ros_ns(int64_t graph_now_ns);
  // The offset once fixed, nullopt before.
  std::optional<int64_t> graph_start_ros_ns() const;

 private:
  RosSession() = default;
  std::unique_ptr<ros::NodeHandle> handle_;
  std::string master_uri_;
  mutable std::mutex mu_;
  std::optional<int64_t> graph_start_ros_ns_;
};

// ros::Time::now() in ns since 1970.
int64_t ros_now_ns();

}  // namespace pushflow::ros_bridge
