// Regenerates the box's assets: the cardboard texture (box_texture.png) and the textured mesh (obj_000001.ply).
//   make_box_assets <output folder>
// The texture is drawn with a fixed seed, so running it again reproduces the shipped files.

#include <sim/box_model.h>
#include <sim/box_texture.h>
#include <sim/world_config.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output folder>\n", argv[0]);
    return 2;
  }
  const std::string folder = argv[1];
  constexpr uint64_t kTextureSeed = 20240607;
  const Eigen::Vector3d size_m = pushflow::sim::BoxConfig().size_m;
  const pushflow::sim::BoxTextureLayout layout = pushflow::sim::make_box_texture_layout(size_m);
  const cv::Mat texture = pushflow::sim::draw_box_texture(layout, kTextureSeed);
  const std::string png = folder + "/box_texture.png";
  if (!cv::imwrite(png, texture, std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 9})) {
    std::fprintf(stderr, "cannot write %s\n", png.c_str());
    return 1;
  }
  const pushflow::sim::BoxMesh mesh = pushflow::sim::make_box_mesh(size_m, layout);
  const pushflow::Status status = pushflow::sim::write_box_ply(mesh, folder + "/obj_000001.ply", "box_texture.png");
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.message().c_str());
    return 1;
  }
  std::printf("wrote %s (%dx%d) and %s/obj_000001.ply\n", png.c_str(), texture.cols, texture.rows, folder.c_str());
  return 0;
}
