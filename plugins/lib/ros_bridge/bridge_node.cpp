#include "ros_bridge/bridge_node.h"

namespace pushflow::ros_bridge {

BridgeNode::BridgeNode() {
  bind_param("master_uri", &session_options_.master_uri, "ROS master, http://HOST:PORT; empty = $ROS_MASTER_URI");
  bind_param("master_timeout_s", &session_options_.master_timeout_s,
             "open() fails when no master answers within this, s", {0.01, 3600});
  bind_param("queue_size", &queue_size_, "roscpp's queue per topic, messages (ROS drops the oldest beyond it)",
             {1, 10000});
}

void BridgeNode::bind_pose_message(PoseMessage* field, const std::string& doc) {
  bind_choice("message", field,
              {{"pose_stamped", PoseMessage::kPoseStamped}, {"odometry", PoseMessage::kOdometry},
               {"tf", PoseMessage::kTf}},
              "geometry_msgs/PoseStamped, nav_msgs/Odometry or tf2_msgs/TFMessage: " + doc);
}

Status BridgeNode::acquire_session() { return RosSession::acquire(session_options_, &session_); }

Status BridgeNode::ros_stamp_ns(const Context& ctx, int64_t graph_ns, int64_t* ros_ns) {
  const std::optional<int64_t> start = graph_start_ros_ns(ctx);
  PF_CHECK(start) << "ROS time has not started: /use_sim_time is true and nothing has published /clock yet (a bag "
                     "played with --clock starts it)";
  *ros_ns = graph_ns + *start;
  return Status::Ok();
}

}  // namespace pushflow::ros_bridge
