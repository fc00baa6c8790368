#pragma once
// Renders the robot's camera view of a PushWorld with MuJoCo's own renderer in a software (OSMesa) OpenGL context:
// no GPU and no display needed. Shadows, reflections and multisampling are off for speed.
//
//   std::unique_ptr<CameraRenderer> renderer;
//   PF_RETURN_IF_ERROR(CameraRenderer::create(*world, &renderer));
//   RenderedFrame frame;
//   PF_RETURN_IF_ERROR(renderer->render(*world, {/*rgb=*/true, /*depth=*/true, /*mask=*/true}, &frame));
//
// Outputs, all at the world's camera resolution, row 0 at the image top (OpenCV convention):
//   rgb   CV_8UC3, RGB order
//   depth CV_32FC1, metres along the camera's optical axis (z_C), 0 where nothing was hit
//   mask  CV_8UC1, 255 where the box is visible, 0 elsewhere (occlusion by the robot's bumper included)
// The camera is world.T_R_C() with intrinsics world.intrinsics(), principal point and non-square pixels included
// (MuJoCo draws square pixels: an fx != fy is drawn at height * fx / fy rows and resampled, area for RGB, nearest
// for depth and mask).
//
// A request may carry a SceneAppearance (render_randomization.h): the floor tint and checker scale and the lights
// it sets apply to the RGB pass only, so mask and depth are those of the unchanged scene.
//
// Threading: an OpenGL context is used by one thread at a time; render() makes it current on the calling thread,
// so calls may come from different threads as long as they do not overlap.

#include <sim/push_world.h>
#include <sim/render_randomization.h>
#include <pushflow/status.h>

#include <opencv2/core.hpp>

#include <memory>

namespace pushflow::sim {

struct RenderRequest {
  bool rgb = true;
  bool depth = false;
  bool mask = false;
  const SceneAppearance* appearance = nullptr;  // not owned; nullptr = the model's own look
};

struct RenderedFrame {
  cv::Mat rgb;    // empty unless requested
  cv::Mat depth;  // empty unless requested
  cv::Mat mask;   // empty unless requested
};

class CameraRenderer {
 public:
  // Creates the OpenGL context and uploads the world's meshes and textures. `world` must outlive the renderer.
  static Status create(const PushWorld& world, std::unique_ptr<CameraRenderer>* renderer);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  // Draws the current state of `world` (the one given to create()).
  Status render(PushWorld& world, const RenderRequest& request, RenderedFrame* frame);

 private:
  struct Impl;
  explicit CameraRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushflow::sim
