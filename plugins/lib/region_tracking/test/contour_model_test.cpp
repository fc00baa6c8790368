// The contour model against the object's mesh and against MuJoCo's own silhouettes: its views cover the sphere, its
// points lie on the mesh's surface, and seen from a view's direction in a rendered frame they lie on the rendered
// mask's contour with their normals pointing out of it; the file round-trips and bad files are refused by name.

#include "region_tracking/contour_model.h"

#include "rendered_scene.h"

#include <pushflow/assets.h>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace pushflow::region_tracking {
namespace {

object_model::TriangleMesh box_mesh() {
  object_model::TriangleMesh mesh;
  EXPECT_TRUE(object_model::read_object_model("obj_000001.ply", 0.001, "model", &mesh).ok());
  return mesh;
}

const ContourModel& small_model() {
  static const ContourModel model = [] {
    ContourModelOptions options;
    options.sphere_subdivisions = 2;
    options.image_size_px = 300;
    ContourModel m;
    EXPECT_TRUE(ContourModel::build(box_mesh(), options, "test", &m).ok());
    return m;
  }();
  return model;
}

TEST(GeodesicDirections, CoverTheSphereEvenly) {
  for (int level = 0; level <= 3; ++level) {
    const std::vector<Eigen::Vector3d> d = geodesic_directions(level);
    EXPECT_EQ(d.size(), static_cast<size_t>(10 * std::pow(4, level) + 2));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : d) {
      EXPECT_NEAR(v.norm(), 1.0, 1e-12);
      sum += v;
    }
    EXPECT_LT(sum.norm(), 1e-9) << "the directions are symmetric about the centre";
  }
  // Every direction on the sphere is within 12 degrees of one of the 162 directions of level 2.
  const std::vector<Eigen::Vector3d> d = geodesic_directions(2);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d probe = Eigen::Vector3d::Random().normalized();
    double best = -1;
    for (const Eigen::Vector3d& v : d) best = std::max(best, v.dot(probe));
    EXPECT_GT(best, std::cos(12.0 * M_PI / 180));
  }
}

TEST(ContourModel, PointsLieOnTheMeshSurfaceWithUnitNormals) {
  const object_model::TriangleMesh mesh = box_mesh();
  const Eigen::Vector3d lo = mesh.min_corner_m(), hi = mesh.max_corner_m();
  const ContourModel& model = small_model();
  ASSERT_EQ(model.views().size(), 162u);
  for (const ContourView& view : model.views()) {
    EXPECT_EQ(view.points.size(), 200u);
    for (const ContourPoint& p : view.points) {
      const Eigen::Vector3d x = p.p_O.cast<double>();
      // On the box's surface: inside its bounds, and within 1 mm of one of its faces.
      EXPECT_TRUE((x.array() >= lo.array() - 1e-3).all() && (x.array() <= hi.array() + 1e-3).all());
      const double to_face = std::min((x - lo).cwiseAbs().minCoeff(), (hi - x).cwiseAbs().minCoeff());
      EXPECT_LT(to_face, 1e-3);
      EXPECT_NEAR(p.n_O.norm(), 1.0f, 1e-4f);
      // The normal points away from the box's centre, not into it.
      EXPECT_GT(p.n_O.cast<double>().dot(x - model.centre_O()), 0.0);
    }
  }
}

// The model's view for the camera's direction, from the views' distance, projected with the true pose into a frame MuJoCo rendered, lies on
// the rendered mask's contour, its normals outwards.
TEST(ContourModel, ViewsMatchRenderedSilhouettes) {
  const ContourModel& model = small_model();
  testing::RenderedScene scene;
  const std::vector<Eigen::Vector3d> directions = geodesic_directions(2);
  int checked_views = 0;
  for (size_t i = 0; i < directions.size(); i += 9) {
    // The box on the optical axis at the views' distance, turned so that the camera looks at it from view i's
    // direction. (From nearer, perspective shows faces that a view from its sphere sees edge-on.)
    const Eigen::Isometry3d T_O_C = viewpoint_pose(directions[i], model.centre_O(), model.options().sphere_radius_m);
    const Eigen::Isometry3d T_C_O = T_O_C.inverse();
    const sim::RenderedFrame frame = scene.render(T_C_O, /*rgb=*/false, /*mask=*/true);
    const ContourView& view = model.nearest_view(T_O_C.translation());
    ASSERT_GT(view.direction_O.cast<double>().dot(directions[i]), 0.9999);
    cv::Mat inner;
    cv::erode(frame.mask, inner, cv::Mat());
    cv::Mat not_edge = (frame.mask - inner) == 0;
    cv::Mat distance;
    cv::distanceTransform(not_edge, distance, cv::DIST_L2, 3);
    int near_edge = 0, outward = 0;
    for (const ContourPoint& p : view.points) {
      const Eigen::Vector3d X = T_C_O * p.p_O.cast<double>();
      const Eigen::Vector2d uv = scene.camera.project(X);
      const Eigen::Vector2d tip = scene.camera.project(X + 0.004 * (T_C_O.linear() * p.n_O.cast<double>()));
      const Eigen::Vector2d n = (tip - uv).normalized();
      const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
      ASSERT_TRUE(u >= 3 && v >= 3 && u < frame.mask.cols - 3 && v < frame.mask.rows - 3);
      if (distance.at<float>(v, u) <= 1.5f) ++near_edge;
      const Eigen::Vector2d out = uv + 3.0 * n, in = uv - 3.0 * n;
      if (!frame.mask.at<uint8_t>(static_cast<int>(std::lround(out.y())), static_cast<int>(std::lround(out.x()))) &&
          frame.mask.at<uint8_t>(static_cast<int>(std::lround(in.y())), static_cast<int>(std::lround(in.x())))) {
        ++outward;
      }
    }
    const double n = static_cast<double>(view.points.size());
    EXPECT_GE(near_edge / n, 0.95) << "view " << i;
    EXPECT_GE(outward / n, 0.90) << "view " << i;
    ++checked_views;
  }
  EXPECT_EQ(checked_views, 18);
}

TEST(ContourModel, RoundTripsThroughItsFile) {
  const ContourModel& model = small_model();
  const std::string path =
      (std::filesystem::temp_directory_path() / ("contour_" + std::to_string(getpid()) + ".pfcontour")).string();
  ASSERT_TRUE(model.save(path).ok());
  ContourModel loaded;
  ASSERT_TRUE(ContourModel::load(path, &loaded).ok());
  EXPECT_EQ(loaded.mesh_sha256(), "test");
  EXPECT_EQ(loaded.options().sphere_subdivisions, 2);
  ASSERT_EQ(loaded.views().size(), model.views().size());
  for (size_t v = 0; v < model.views().size(); ++v) {
    ASSERT_EQ(loaded.views()[v].points.size(), model.views()[v].points.size());
    EXPECT_EQ(loaded.views()[v].points.back().p_O, model.views()[v].points.back().p_O);
    EXPECT_EQ(loaded.views()[v].points.back().n_O, model.views()[v].points.back().n_O);
  }

  // A point that is not a number, a truncated file and one of another kind are refused, naming the file.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    // The first point of view 0: after the header (magic 8, options 20, centre 24, SHA 64, view count 4 bytes) and
    // the view's direction (12) and point count (4).
    f.seekp(8 + 20 + 24 + 64 + 4 + 12 + 4);
    const float nan = std::nanf("");
    f.write(reinterpret_cast<const char*>(&nan), sizeof nan);
  }
  Status not_finite = ContourModel::load(path, &loaded);
  EXPECT_NE(not_finite.message().find("view 0: a point or normal is not finite"), std::string::npos)
      << not_finite.message();
  ASSERT_TRUE(model.save(path).ok());
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 10);
  Status status = ContourModel::load(path, &loaded);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find(path), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("truncated"), std::string::npos) << status.message();
  std::ofstream(path, std::ios::trunc) << "ply\nformat ascii 1.0\n";
  status = ContourModel::load(path, &loaded);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not a contour model"), std::string::npos) << status.message();
  std::filesystem::remove(path);
  EXPECT_FALSE(ContourModel::load(path, &loaded).ok());
}

TEST(ContourModel, RefusesBadOptions) {
  ContourModelOptions options;
  options.sphere_radius_m = 0.05;  // inside the box
  ContourModel model;
  EXPECT_NE(ContourModel::build(box_mesh(), options, "", &model).message().find("inside the mesh"), std::string::npos);
  options = ContourModelOptions{};
  options.points_per_view = 2;
  EXPECT_FALSE(ContourModel::build(box_mesh(), options, "", &model).ok());
  EXPECT_FALSE(ContourModel::build(object_model::TriangleMesh{}, ContourModelOptions{}, "", &model).ok());
}

}  // namespace
}  // namespace pushflow::region_tracking
