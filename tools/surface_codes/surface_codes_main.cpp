// pushflow-surface-codes: samples an object mesh densely, builds hierarchical surface codes by recursive balanced
// 2-means, and writes the class -> 3D point dictionary (format in plugins/lib/surface_codes/include/surface_codes/
// code_book.h).
//
//   pushflow-surface-codes --mesh plugins/sim_world/assets/obj_000001.ply
//       --out plugins/zebrapose/assets/obj_000001.pfcodes [--levels 16] [--points-per-class 4] [--seed 1]
//       [--metres-per-unit 0.001]

#include "surface_codes/code_book.h"
#include "surface_codes/code_builder.h"
#include "surface_codes/surface_sampling.h"
#include "surface_codes/triangle_mesh.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

void print_usage() {
  std::fprintf(stderr,
               "usage: pushflow-surface-codes --mesh MODEL.ply --out CODES.pfcodes [--levels 16]\n"
               "         [--points-per-class 4] [--seed 1] [--metres-per-unit 0.001]\n"
               "Samples levels-bit surface codes of the mesh (2^levels classes, points-per-class surface points\n"
               "each) and writes the class -> 3D point dictionary.\n");
}

bool parse_arguments(int argc, char** argv, Arguments* args, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") return false;
    if (i + 1 >= argc) {
      *error = "flag " + flag + " needs a value";
      return false;
    }
    const std::string value = argv[++i];
    char* end = nullptr;
    if (flag == "--mesh") {
      args->mesh_path = value;
    } else if (flag == "--out") {
      args->out_path = value;
    } else if (flag == "--levels") {
      args->levels = static_cast<int>(std::strtol(value.c_str(), &end, 10));
      if (*end || args->levels < 1 || args->levels > 24) *error = "--levels must be an integer in 1..24";
    } else if (flag == "--points-per-class") {
      args->points_per_class = static_cast<int>(std::strtol(value.c_str(), &end, 10));
      if (*end || args->points_per_class < 1 || args->points_per_class > 1000) {
        *error = "--points-per-class must be an integer in 1..1000";
      }
    } else if (flag == "--seed") {
      args->seed = std::strtoull(value.c_str(), &end, 10);
      if (*end) *error = "--seed must be a non-negative integer";
    } else if (flag == "--metres-per-unit") {
      args->metres_per_unit = std::strtod(value.c_str(), &end);
      if (*end || !(args->metres_per_unit > 0)) *error = "--metres-per-unit must be a positive number";
    } else {
      *error = "unknown flag " + flag;
    }
    if (!error->empty()) return false;
  }
  if (args->mesh_path.empty() || args->out_path.empty()) *error = "--mesh and --out are required";
  return error->empty();
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  std::string error;
  if (!parse_arguments(argc, argv, &args, &error)) {
    if (!error.empty()) std::fprintf(stderr, "pushflow-surface-codes: %s\n", error.c_str());
    print_usage();
    return error.empty() ? 0 : 2;
  }

  surface_codes::TriangleMesh mesh;
  pushflow::Status status = surface_codes::read_ply_mesh(args.mesh_path, args.metres_per_unit, &mesh);
  if (!status.ok()) {
    std::fprintf(stderr, "pushflow-surface-codes: %s\n", status.message().c_str());
    return 1;
  }

  const auto start = std::chrono::steady_clock::now();
  const int64_t num_points = (int64_t{1} << args.levels) * args.points_per_class;
  const auto points = surface_codes::sample_surface_points(mesh, num_points, args.seed);
  if (points.empty()) {
    std::fprintf(stderr, "pushflow-surface-codes: mesh '%s' has no surface area\n", args.mesh_path.c_str());
    return 1;
  }
  const auto classes = surface_codes::assign_surface_codes(points, {args.levels, 20});
  const auto book = surface_codes::CodeBook::from_assignment(args.levels, points, classes, args.seed);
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
