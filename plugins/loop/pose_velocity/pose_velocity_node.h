#pragma once
// pose_velocity: a robot's planar state from its pose stream alone, for robots whose pose comes from motion capture
// or a localizer that gives no twist (ros_pose_source, rosbag_source). x, y and theta are the pose's; v and w are
// finite differences over window_s (plugins/lib/filters/pose_velocity.h).
//
//   robot_pose (Pose T_W_R, EXACT: drives) --> [ pose_velocity ] --> robot_state (RobotState in W, same stamp)
//
// One state per pose, at the pose's stamp; v and w are zero until a second pose. A pose that is not a rotation or
// not finite is an error of that firing, and one whose stamp repeats the last is passed over (metric
// repeated_stamps): neither moves the estimate.
//
// Example config:
//   node { name: "robot_velocity" plugin: "pose_velocity" input { port: "robot_pose" from: "robot.pose" } }

#include <filters/pose_velocity.h>
#include <pushflow/pushflow.h>

#include <cstdint>
#include <optional>

namespace pushflow::pose_velocity {

struct PoseVelocityOptions {
  double window_s = 0.05;  // velocities are differences over this span of poses, s
};

class PoseVelocityNode : public Node {
 public:
  PoseVelocityNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  PoseVelocityOptions options_;
  InputPort<msg::Pose> robot_pose_;
  OutputPort<msg::RobotState> robot_state_;
  std::optional<filters::PoseVelocity> velocity_;
  int64_t repeated_stamps_ = 0;
};

}  // namespace pushflow::pose_velocity
