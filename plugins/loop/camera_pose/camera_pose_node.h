#pragma once
// camera_pose: stamps the camera's world pose into each frame, T_W_C = T_W_R(t) T_R_C, from a robot pose stream
// interpolated at the frame's time t. A frame carries its camera (pushflow/image.h), and the vision stages read T_W_C
// from it; sources that know the robot's pose stamp it at capture (sim_world, bop_player), and this node does it for
// the others: a ROS camera, a bag, or any graph whose robot pose comes from somewhere else (motion capture,
// odometry).
//
//   image (ImageFrame, EXACT: drives) -------------------+--> camera_pose --> image (ImageFrame with T_W_C)
//   robot_pose (Pose T_W_R, LATEST_BEFORE, interpolated) -+
//
// The pixels are shared, never copied. A T_W_C already in the frame is replaced. A frame whose robot pose or T_R_C is
// malformed goes on without T_W_C (so the stages downstream answer it as a frame without a camera pose) and the
// node reports an error for it.
//
// Example config:
//   node { name: "camera" plugin: "camera_pose"
//          input { port: "image" from: "robot.image" }
//          input { port: "robot_pose" from: "mocap.robot_pose" } }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

namespace pushflow::camera_pose {

class CameraPoseNode : public Node {
 public:
  CameraPoseNode();
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  InputPort<ImageFrame> image_in_;
  InputPort<msg::Pose> robot_pose_;
  OutputPort<ImageFrame> image_out_;
  int64_t frames_ = 0, unposed_ = 0;
};

}  // namespace pushflow::camera_pose
