#pragma once
// Test fixture: the simulated world's camera on its robot at the origin, the box put anywhere in front of it, and
// the frame MuJoCo's renderer draws of it (RGB and the box's mask), with the camera and the true T_C_O.

#include <sim/camera_renderer.h>
#include <sim/push_world.h>

#include <gtest/gtest.h>

#include <memory>

namespace pushflow::region_tracking::testing {

struct RenderedScene {
  std::unique_ptr<sim::PushWorld> world;
  std::unique_ptr<sim::CameraRenderer> renderer;
  camera::PinholeCamera camera;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  double box_centre_height_m = 0;  // of the box resting on the floor

  RenderedScene() {
    EXPECT_TRUE(sim::PushWorld::create(sim::PushWorldConfig{}, &world).ok());
    box_centre_height_m = world->T_W_O().translation().z();
    world->teleport(sim::RobotPlanarState{}, Eigen::Isometry3d::Identity());
    EXPECT_TRUE(sim::CameraRenderer::create(*world, &renderer).ok());
    camera = world->intrinsics();
    T_W_C = world->T_W_R() * world->T_R_C();
  }

  // Draws the box at T_C_O.
  sim::RenderedFrame render(const Eigen::Isometry3d& T_C_O, bool rgb = true, bool mask = true) {
    world->teleport(sim::RobotPlanarState{}, T_W_C * T_C_O);
    sim::RenderRequest request;
    request.rgb = rgb;
    request.mask = mask;
    sim::RenderedFrame frame;
    EXPECT_TRUE(renderer->render(*world, request, &frame).ok());
    return frame;
  }
};

}  // namespace pushflow::region_tracking::testing
