// Time per RoI of the ground-truth code map (ray casting), and of decoding a 17 x 128 x 128 code map into
// correspondences (the same decode the network's output goes through). Uses the shipped box and code book.
//
//   build/<dir>/bin/render_codes_benchmark

#include "surface_codes/code_map.h"
#include "surface_codes/code_map_decoder.h"
#include "surface_codes/code_map_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace {

double median_ms(int iterations, const std::function<void()>& work) {
  std::vector<double> times_ms;
  for (int i = 0; i < iterations; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times_ms.begin(), times_ms.end());
  return times_ms[times_ms.size() / 2];
}

}  // namespace

int main() {
  surface_codes::TriangleMesh mesh;
  surface_codes::CodeBook book;
  pushflow::Status status =
      surface_codes::read_ply_mesh(pushflow::asset_path("obj_000001.ply"), 0.001, &mesh);
  if (status.ok()) status = surface_codes::CodeBook::read(pushflow::asset_path("obj_000001.pfcodes"), &book);
  if (!status.ok()) {
    std::fprintf(stderr, "render_codes_benchmark: %s\n", status.message().c_str());
    return 1;
  }
  const surface_codes::CodeMapRenderer renderer(mesh, book);
  const surface_codes::PinholeCamera camera{260.8335, 260.8335, 320.0, 180.0, 640, 360};
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.05, 0.12, 1.25) *
                                  Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(-1.3, Eigen::Vector3d::UnitX());
  const surface_codes::RoiGeometry roi = surface_codes::RoiGeometry::from_square(200.0, 60.0, 240.0, 256);

  surface_codes::RenderedCodeMap rendered;
  const double render_ms = median_ms(50, [&] { rendered = renderer.render(T_C_O, camera, roi, 128); });
  const std::vector<cv::Mat> channels = surface_codes::class_map_to_channels(rendered.class_map, book.levels());
  pushflow::msg::Correspondences out;
  const double decode_ms =
      median_ms(200, [&] { status = surface_codes::decode_code_map(channels, roi, book, {}, &out); });
  std::printf("render_codes: ray-cast 128x128 code map %.2f ms, decode 17x128x128 -> %d pairs %.3f ms (median)\n",
              render_ms, out.pair_size(), decode_ms);
  return status.ok() ? 0 : 1;
}
