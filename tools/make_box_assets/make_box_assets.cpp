// make_box_assets: draws a box's cardboard texture (box_texture.png) and writes its textured mesh (obj_000001.ply)
// into a folder, for the shipped box or one of another size.
//
//   make_box_assets plugins/assets                         the shipped 0.49 x 0.33 x 0.365 m box
//   make_box_assets my_box --size-m 0.40,0.30,0.25         another box
//
// The texture is drawn with a fixed seed, so the same command writes the same bytes. With the code book made by
// pushflow-surface-codes from the mesh, the folder describes the box to every plugin: point $PUSHFLOW_ASSETS_DIR at
// it (pushflow/assets.h).

#include <sim/box_model.h>
#include <sim/box_texture.h>
#include <sim/world_config.h>

#include <tool_cli.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace cli = pushflow::tool_cli;
  std::string folder;
  std::vector<double> size_m;
  uint64_t seed = 20240607;
  CLI::App app{"", "make_box_assets"};
  cli::configure(&app,
                 "usage: make_box_assets FOLDER [--size-m X,Y,Z] [--seed N]\n\n"
                 "Writes FOLDER/box_texture.png (cardboard with marks that differ on every face) and\n"
                 "FOLDER/obj_000001.ply (the box in millimetres, frame at its centre, textured).");
  app.add_option("folder", folder, "output folder (created when missing)")->required();
  app.add_option("--size-m", size_m, "box size along x_O, y_O, z_O in metres (default 0.49,0.33,0.365)")
      ->delimiter(',')
      ->expected(3)
      ->option_text("X,Y,Z")
      ->transform(cli::Number(0.02, 5.0));
  app.add_option("--seed", seed, "texture seed (default 20240607, the shipped texture's)")
      ->option_text("N")
      ->transform(cli::Integer<uint64_t>(0, UINT64_MAX));
  if (const int rc = cli::parse(&app, "make_box_assets", argc, argv); rc >= 0) return rc;

  const Eigen::Vector3d size = size_m.empty() ? pushflow::sim::BoxConfig().size_m
                                              : Eigen::Vector3d(size_m[0], size_m[1], size_m[2]);
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    std::fprintf(stderr, "make_box_assets: cannot create %s: %s\n", folder.c_str(), error.message().c_str());
    return 1;
  }
  const pushflow::sim::BoxTextureLayout layout = pushflow::sim::make_box_texture_layout(size);
  const cv::Mat texture = pushflow::sim::draw_box_texture(layout, seed);
  const std::string png = folder + "/box_texture.png";
  if (!cv::imwrite(png, texture, std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 9})) {
    std::fprintf(stderr, "make_box_assets: cannot write %s\n", png.c_str());
    return 1;
  }
  const pushflow::sim::BoxMesh mesh = pushflow::sim::make_box_mesh(size, layout);
  const pushflow::Status status = pushflow::sim::write_box_ply(mesh, folder + "/obj_000001.ply", "box_texture.png");
  if (!status.ok()) {
    std::fprintf(stderr, "make_box_assets: %s\n", status.message().c_str());
    return 1;
  }
  std::printf("wrote %s (%dx%d) and %s/obj_000001.ply (%.3f x %.3f x %.3f m)\n", png.c_str(), texture.cols,
              texture.rows, folder.c_str(), size.x(), size.y(), size.z());
  return 0;
}
