#pragma once
// render_gt: the depth and the box's visible mask of a recorded camera frame, rendered from the models at the
// frame's motion-capture poses: what a BOP dataset needs beside the image (bop_writer's depth and mask inputs).
//
//   image (ImageFrame, its camera: K, size, T_R_C) ----------------------------+
//   robot_pose T_W_R, object_pose T_W_O (interpolated at the frame's stamp) ---+--> [ render_gt ] --> depth, mask
//
// The scene is the simulated world's (plugins/lib/sim, MuJoCo + OSMesa): the box model (obj_000001.ply of
// assets_dir) at the frame's T_R_O = T_W_R^-1 T_W_O, whole 6-DoF, the robot's body (bumper included) as the world
// models it, robot_length_m x robot_width_m, which hides the parts of the box behind the bumper, and the floor plane
// of the robot frame (z_R = 0). The camera is the frame's: its K, its image size and its T_R_C. So the relative
// geometry is the recording's, whatever the motion-capture room's frame. An optional occluder_mask (a fixed image,
// as the camera is fixed on the robot) hides the box where it is nonzero too: parts of the robot the model lacks.
//
// Outputs, at the image's stamp, carrying the image's camera:
//   depth  CV_32FC1, metres along z_C (box, robot body and floor), 0 where nothing was hit
//   mask   CV_8UC1, 255 where the box is visible
// A frame whose poses are older than max_pose_age_s (a gap in the motion capture) gets neither, and is counted.
//
// Example config (bag to BOP):
//   node {
//     name: "render" plugin: "render_gt"
//     input { port: "image" from: "bag.image" }
//     input { port: "robot_pose" from: "bag.robot_pose" }
//     input { port: "object_pose" from: "bag.object_pose" }
//   }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <sim/camera_renderer.h>
#include <sim/push_world.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>

namespace pushflow::render_gt {

class RenderGtNode : public Node {
 public:
  struct Options {
    std::string assets_dir;         // folder with obj_000001.ply and box_texture.png; empty = the shared assets
    double robot_length_m = 0.99;   // the robot's body along x_R, bumper included (the simulated Husky's)
    double robot_width_m = 0.67;    // along y_R: the bumper's width
    std::string occluder_mask;      // PNG of the image's size: nonzero pixels hide the box; empty = none
    double max_pose_age_s = 0.1;    // frames whose poses are older than this are not rendered
  };

  RenderGtNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // Builds the world for the frame's camera when it is the first or differs from the last.
  Status prepare(const msg::CameraInfo& camera, Context& ctx);

  InputPort<ImageFrame> image_;
  InputPort<msg::Pose> robot_pose_;
  InputPort<msg::Pose> object_pose_;
  OutputPort<ImageFrame> depth_;
  OutputPort<ImageFrame> mask_;

  Options options_;
  cv::Mat occluder_;  // CV_8UC1, 255 = hidden; empty = none
  std::unique_ptr<sim::PushWorld> world_;
  std::unique_ptr<sim::CameraRenderer> renderer_;
  msg::CameraInfo world_camera_;  // the camera world_ was built for
  Eigen::Isometry3d T_W_R_scene_ = Eigen::Isometry3d::Identity();  // the robot's pose in world_
  int64_t rendered_ = 0;
  int64_t stale_ = 0;
};

}  // namespace pushflow::render_gt
