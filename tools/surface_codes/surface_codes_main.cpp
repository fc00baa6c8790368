// pushflow-surface-codes: samples an object mesh densely, builds hierarchical surface codes by recursive balanced
// 2-means, and writes the class -> 3D point dictionary (format in plugins/lib/surface_codes/include/surface_codes/
// code_book.h).
//
//   pushflow-surface-codes --mesh plugins/assets/obj_000001.ply
//       --out plugins/assets/obj_000001.pfcodes [--levels 16] [--points-per-class 4] [--seed 1]
//       [--metres-per-unit 0.001]

#include "surface_codes/code_book.h"
#include "surface_codes/code_builder.h"
#include "surface_codes/surface_sampling.h"
#include "object_model/triangle_mesh.h"

#include <tool_cli.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace {

struct Arguments {
  std::string mesh_path;
  std::string out_path;
  int levels = 16;
  int points_per_class = 4;
  uint64_t seed = 1;
  double metres_per_unit = 0.001;  // BOP models are in millimetres
};

// Parses the command line into args; returns -1 to go on, else the exit code (0 after --help, 1 on bad input).
int parse_arguments(int argc, char** argv, Arguments* args) {
  namespace cli = pushflow::tool_cli;
  CLI::App app{"", "pushflow-surface-codes"};
  cli::configure(&app,
                 "usage: pushflow-surface-codes --mesh MODEL.ply --out CODES.pfcodes [--levels 16]\n"
                 "         [--points-per-class 4] [--seed 1] [--metres-per-unit 0.001]\n\n"
                 "Samples levels-bit surface codes of the mesh (2^levels classes, points-per-class surface points\n"
                 "each) and writes the class -> 3D point dictionary.");
  app.add_option("--mesh", args->mesh_path, "the object mesh (PLY)")->option_text("MODEL.ply")->required();
  app.add_option("--out", args->out_path, "the code book to write")->option_text("CODES.pfcodes")->required();
  app.add_option("--levels", args->levels, "code bits: 2^levels classes (default 16)")
      ->option_text("N")
      ->transform(cli::Integer(1, 24));
  app.add_option("--points-per-class", args->points_per_class, "surface points sampled per class (default 4)")
      ->option_text("N")
      ->transform(cli::Integer(1, 1000));
  app.add_option("--seed", args->seed, "sampling and clustering seed (default 1)")
      ->option_text("S")
      ->transform(cli::Integer<uint64_t>(0, std::numeric_limits<uint64_t>::max()));
  app.add_option("--metres-per-unit", args->metres_per_unit, "the mesh's unit in metres (default 0.001: BOP's mm)")
      ->option_text("M")
      ->transform(cli::Number(0.0, 1e6, true));
  return cli::parse(&app, "pushflow-surface-codes", argc, argv);
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (const int rc = parse_arguments(argc, argv, &args); rc >= 0) return rc;

  pushflow::object_model::TriangleMesh mesh;
  pushflow::Status status = pushflow::object_model::read_ply_mesh(args.mesh_path, args.metres_per_unit, &mesh);
  if (!status.ok()) {
    std::fprintf(stderr, "pushflow-surface-codes: %s\n", status.message().c_str());
    return 1;
  }

  const auto start = std::chrono::steady_clock::now();
  const int64_t num_points = (int64_t{1} << args.levels) * args.points_per_class;
  const auto points = pushflow::surface_codes::sample_surface_points(mesh, num_points, args.seed);
  if (points.empty()) {
    std::fprintf(stderr, "pushflow-surface-codes: mesh '%s' has no surface area\n", args.mesh_path.c_str());
    return 1;
  }
  const auto classes = pushflow::surface_codes::assign_surface_codes(points, {args.levels, 20});
  const auto book = pushflow::surface_codes::CodeBook::from_assignment(args.levels, points, classes, args.seed);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  status = book.write(args.out_path);
  if (!status.ok()) {
    std::fprintf(stderr, "pushflow-surface-codes: %s\n", status.message().c_str());
    return 1;
  }

  // Mean distance of a surface point to its class point: the resolution of the finest codes.
  double spread_m = 0;
  for (size_t i = 0; i < points.size(); ++i) spread_m += (points[i] - book.point_m(classes[i])).norm();
  spread_m /= static_cast<double>(points.size());
  std::printf("%s: %d levels, %u classes (%u empty), %lld surface points (seed %llu) over %.4f m^2, "
              "mean point-to-class distance %.2f mm, built in %.1f s\n",
              args.out_path.c_str(), args.levels, book.num_classes(), book.num_empty_classes(),
              static_cast<long long>(points.size()), static_cast<unsigned long long>(args.seed),
              mesh.surface_area_m2(), 1000.0 * spread_m, seconds);
  return 0;
}
