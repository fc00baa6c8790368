// pushflow-contour-model: builds the region tracker's contour model of an object mesh, the contour points and
// normals of its silhouette seen from a geodesic sphere of viewpoints (plugins/lib/region_tracking/contour_model.h),
// and writes it as a .pfcontour file naming the mesh by its SHA-256.
//
//   pushflow-contour-model --mesh plugins/assets/obj_000001.ply
//       --out plugins/loop/region_tracker/assets/obj_000001.pfcontour [--subdivisions 3] [--points 200]
//       [--radius-m 0.8] [--image-px 400] [--metres-per-unit 0.001]

#include "model_card/sha256.h"
#include "object_model/triangle_mesh.h"
#include "region_tracking/contour_model.h"

#include <tool_cli.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace {

struct Arguments {
  std::string mesh_path;
  std::string out_path;
  pushflow::region_tracking::ContourModelOptions model;
  double metres_per_unit = 0.001;  // BOP models are in millimetres
};

// Parses the command line into args; returns -1 to go on, else the exit code (0 after --help, 1 on bad input).
int parse_arguments(int argc, char** argv, Arguments* args) {
  namespace cli = pushflow::tool_cli;
  CLI::App app{"", "pushflow-contour-model"};
  cli::configure(&app,
                 "usage: pushflow-contour-model --mesh MODEL.ply --out MODEL.pfcontour [--subdivisions 3]\n"
                 "         [--points 200] [--radius-m 0.8] [--image-px 400] [--metres-per-unit 0.001]\n\n"
                 "Ray casts the mesh's silhouette from 10 * 4^subdivisions + 2 viewpoints radius-m from its centre\n"
                 "and writes, for each, `points` contour points with their outward normals: the region tracker's\n"
                 "model (plugins/loop/region_tracker).");
  app.add_option("--mesh", args->mesh_path, "the object mesh (PLY)")->option_text("MODEL.ply")->required();
  app.add_option("--out", args->out_path, "the contour model to write")->option_text("MODEL.pfcontour")->required();
  app.add_option("--subdivisions", args->model.sphere_subdivisions,
                 "geodesic sphere subdivisions (default 3: 642 viewpoints)")
      ->option_text("N")
      ->transform(cli::Integer(0, 5));
  app.add_option("--points", args->model.points_per_view, "contour points per viewpoint (default 200)")
      ->option_text("N")
      ->transform(cli::Integer(8, 10000));
  app.add_option("--radius-m", args->model.sphere_radius_m,
                 "viewpoint distance from the mesh's centre, m (default 0.8, the camera's distance to the box in a "
                 "push)")
      ->option_text("M")
      ->transform(cli::Number(0.0, 1e3, true));
  app.add_option("--image-px", args->model.image_size_px, "silhouette image size per viewpoint (default 400)")
      ->option_text("N")
      ->transform(cli::Integer(32, 4096));
  app.add_option("--metres-per-unit", args->metres_per_unit, "the mesh's unit in metres (default 0.001: BOP's mm)")
      ->option_text("M")
      ->transform(cli::Number(0.0, 1e6, true));
  return cli::parse(&app, "pushflow-contour-model", argc, argv);
}

int fail(const pushflow::Status& status) {
  std::fprintf(stderr, "pushflow-contour-model: %s\n", status.message().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (const int rc = parse_arguments(argc, argv, &args); rc >= 0) return rc;

  pushflow::object_model::TriangleMesh mesh;
  if (auto s = pushflow::object_model::read_ply_mesh(args.mesh_path, args.metres_per_unit, &mesh); !s.ok()) {
    return fail(s);
  }
  std::string sha256;
  if (auto s = pushflow::model_card::sha256_file_hex(args.mesh_path, &sha256); !s.ok()) return fail(s);

  const auto start = std::chrono::steady_clock::now();
  pushflow::region_tracking::ContourModel model;
  if (auto s = pushflow::region_tracking::ContourModel::build(mesh, args.model, sha256, &model); !s.ok()) {
    return fail(s.prepend(args.mesh_path + ": "));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (auto s = model.save(args.out_path); !s.ok()) return fail(s);

  size_t points = 0;
  for (const auto& view : model.views()) points += view.points.size();
  std::printf("%s: %zu viewpoints at %.2f m, %zu contour points (mesh sha256 %s), built in %.1f s\n",
              args.out_path.c_str(), model.views().size(), args.model.sphere_radius_m, points, sha256.c_str(),
              seconds);
  return 0;
}
