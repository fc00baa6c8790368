// Measures the simulated world: milliseconds per rendered camera frame (RGB alone; RGB + depth + mask) at 640x360
// and 1280x720, and physics steps per second while pushing. Prints a table; not a test.
//   sim_world_benchmark [--frames N] [--save-frame path.png]

#include <sim/camera_renderer.h>
#include <sim/push_world.h>
#include <pushflow/testing/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

namespace {

using pushflow::sim::CameraRenderer;
using pushflow::sim::PushWorld;
using pushflow::sim::PushWorldConfig;
using pushflow::sim::RenderedFrame;
using pushflow::sim::RenderRequest;
namespace bench = pushflow::testing;

bool make_world(int width, int height, std::unique_ptr<PushWorld>* world) {
  PushWorldConfig config;
  config.camera.width_px = width;
  config.camera.height_px = height;
  const pushflow::Status s = PushWorld::create(config, world);
  if (!s.ok()) std::fprintf(stderr, "%s\n", s.message().c_str());
  return s.ok();
}

// Renders `frames` frames while the robot pushes (so every frame shows a new state; the physics is not timed) after
// one warm-up frame (it uploads the textures).
bench::Timing time_render(PushWorld& world, CameraRenderer& renderer, const RenderRequest& request, int frames) {
  RenderedFrame frame;
  bench::BenchmarkOptions options;
  options.warmup = 1;
  options.iterations = frames;
  pushflow::Status s;
  return bench::time_calls(
      options,
      [&](int) {
        if (!s.ok()) std::fprintf(stderr, "%s\n", s.message().c_str());
        world.set_command(0.5, 0.2);
        world.advance_by(1.0 / 15);
      },
      [&](int) { s = renderer.render(world, request, &frame); });
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  std::string save_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--save-frame") && i + 1 < argc) save_path = argv[++i];
  }
  std::printf("ms per frame, mean / p50 / p99 over %d frames\n", frames);
  const bench::BenchmarkTable table({"size", "RGB", "RGB+depth+mask"});
  for (auto [w, h] : {std::pair{640, 360}, std::pair{1280, 720}}) {
    std::unique_ptr<PushWorld> world;
    if (!make_world(w, h, &world)) return 1;
    world->reset(1);
    std::unique_ptr<CameraRenderer> renderer;
    const pushflow::Status s = CameraRenderer::create(*world, &renderer);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    const bench::Timing rgb = time_render(*world, *renderer, {true, false, false}, frames);
    const bench::Timing all = time_render(*world, *renderer, {true, true, true}, frames);
    table.row({std::to_string(w) + "x" + std::to_string(h), bench::timing_cell(rgb, 2), bench::timing_cell(all, 2)});
    if (!save_path.empty() && w == 640) {
      world->reset(1);
      world->advance_by(0.2);
      RenderedFrame frame;
      (void)renderer->render(*world, {true, true, true}, &frame);
      cv::Mat bgr;
      cv::cvtColor(frame.rgb, bgr, cv::COLOR_RGB2BGR);
      cv::imwrite(save_path, bgr);
      cv::imwrite(save_path + ".mask.png", frame.mask);
      cv::Mat depth8;
      frame.depth.convertTo(depth8, CV_8UC1, 255.0 / 3.0);
      cv::imwrite(save_path + ".depth.png", depth8);
    }
  }

  // Physics alone: a trial of pushing with a gentle turn, timed over many steps.
  std::unique_ptr<PushWorld> world;
  if (!make_world(640, 360, &world)) return 1;
  world->reset(7);
  const int steps = 60000;
  bench::BenchmarkOptions once;
  once.warmup = 0;
  once.iterations = 1;
  const double seconds = bench::time_calls(once, [&](int) {
                           for (int i = 0; i < steps; ++i) {
                             if (i % 60 == 0) world->set_command(0.6, 0.1);
                             world->step();
                           }
                         }).mean_ms / 1000.0;
  const double sim_seconds = steps / world->physics_hz();
  std::printf("physics: %.0f steps/s at %.0f Hz (real-time factor %.1f), %d steps, box in contact: %s\n",
              steps / seconds, world->physics_hz(), sim_seconds / seconds, steps,
              world->in_contact() ? "yes" : "no");
  return 0;
}
