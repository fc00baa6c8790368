// Time per RoI of the ground-truth code map (ray casting), and of decoding a 17 x 128 x 128 code map into
// correspondences (the same decode the network's output goes through). Uses the shipped box and code book.
//
//   build/<dir>/bin/render_codes_benchmark

#include "surface_codes/code_map.h"
#include "surface_codes/code_map_decoder.h"
#include "surface_codes/code_map_renderer.h"

#include <pushflow/assets.h>
#include <pushflow/testing/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

using pushflow::testing::BenchmarkOptions;
using pushflow::testing::BenchmarkTable;
using pushflow::testing::cell;
using pushflow::testing::time_calls;
using pushflow::testing::Timing;

int main() {
  pushflow::object_model::TriangleMesh mesh;
  pushflow::surface_codes::CodeBook book;
  pushflow::Status status =
      pushflow::object_model::read_ply_mesh(pushflow::asset_path("obj_000001.ply"), 0.001, &mesh);
  if (status.ok()) status = pushflow::surface_codes::CodeBook::read(pushflow::asset_path("obj_000001.pfcodes"), &book);
  if (!status.ok()) {
    std::fprintf(stderr, "render_codes_benchmark: %s\n", status.message().c_str());
    return 1;
  }
  const pushflow::surface_codes::CodeMapRenderer renderer(mesh, book);
  const pushflow::camera::PinholeCamera camera{260.8335, 260.8335, 320.0, 180.0, 640, 360};
  const Eigen::Isometry3d T_C_O = Eigen::Translation3d(0.05, 0.12, 1.25) *
                                  Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(-1.3, Eigen::Vector3d::UnitX());
  const pushflow::roi::RoiGeometry roi = pushflow::roi::RoiGeometry::from_square(200.0, 60.0, 240.0, 256);

  pushflow::surface_codes::RenderedCodeMap rendered;
  BenchmarkOptions render_options;
  render_options.iterations = 50;
  const Timing render = time_calls(render_options, [&](int) { rendered = renderer.render(T_C_O, camera, roi, 128); });
  const std::vector<cv::Mat> channels = pushflow::surface_codes::class_map_to_channels(rendered.class_map, book.levels());
  pushflow::msg::Correspondences out;
  BenchmarkOptions decode_options;
  decode_options.iterations = 200;
  const Timing decode = time_calls(
      decode_options, [&](int) { status = pushflow::surface_codes::decode_code_map(channels, roi, book, {}, &out); });
  const BenchmarkTable table({"render_codes, per RoI", "mean ms", "p50 ms", "p99 ms", "calls"});
  table.row({"ray-cast 128x128 code map", cell(render.mean_ms, 2), cell(render.p50_ms, 2), cell(render.p99_ms, 2),
             std::to_string(render.iterations)});
  table.row({"decode 17x128x128 -> " + std::to_string(out.pair_size()) + " pairs", cell(decode.mean_ms),
             cell(decode.p50_ms), cell(decode.p99_ms), std::to_string(decode.iterations)});
  return status.ok() ? 0 : 1;
}
