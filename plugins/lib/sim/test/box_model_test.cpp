// The box model: texture layout, mesh geometry, PLY round trip, and the shipped assets matching the generator.

#include <pushflow/assets.h>
#include <sim/box_model.h>
#include <sim/world_config.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>

namespace pushflow::sim {
namespace {

const Eigen::Vector3d kSize = BoxConfig().size_m;

TEST(BoxTextureLayout, FacesAreDisjointAndInsideTheImage) {
  const BoxTextureLayout layout = make_box_texture_layout(kSize);
  const cv::Rect image(0, 0, layout.width_px, layout.height_px);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ((layout.face_rects[i] & image), layout.face_rects[i]) << "face " << i;
    for (int j = i + 1; j < 6; ++j) EXPECT_TRUE((layout.face_rects[i] & layout.face_rects[j]).empty()) << i << "," << j;
  }
  // Side faces keep the box's proportions: -y is 0.49 m wide and 0.365 m high.
  EXPECT_NEAR(layout.face_rects[0].width / kBoxTexturePxPerM, 0.49, 0.002);
  EXPECT_NEAR(layout.face_rects[0].height / kBoxTexturePxPerM, 0.365, 0.002);
}

TEST(BoxMesh, HasTwentyFourVerticesTwelveOutwardTriangles) {
  const BoxMesh mesh = make_box_mesh(kSize, make_box_texture_layout(kSize));
  ASSERT_EQ(mesh.positions_m.size(), 24u);
  ASSERT_EQ(mesh.triangles.size(), 12u);
  EXPECT_TRUE(mesh.extent_m().isApprox(kSize, 1e-12));
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions_m[t[0]], b = mesh.positions_m[t[1]], c = mesh.positions_m[t[2]];
    const Eigen::Vector3d winding_normal = (b - a).cross(c - a).normalized();
    EXPECT_GT(winding_normal.dot(mesh.normals[t[0]]), 0.999);  // counter-clockwise seen from outside
    EXPECT_GT(winding_normal.dot(a), 0.0);                      // faces away from the centre
  }
  for (const auto& uv : mesh.uv) {
    EXPECT_GE(uv.minCoeff(), 0.0);
    EXPECT_LE(uv.maxCoeff(), 1.0);
  }
}

TEST(BoxMesh, TextureCoordinatesLandOnTheirFaceRectangle) {
  const BoxTextureLayout layout = make_box_texture_layout(kSize);
  const BoxMesh mesh = make_box_mesh(kSize, layout);
  for (int f = 0; f < 6; ++f) {
    const cv::Rect& r = layout.face_rects[f];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d uv = mesh.uv[4 * f + k];
      const double col = uv.x() * layout.width_px, row = (1.0 - uv.y()) * layout.height_px;
      EXPECT_GE(col, r.x - 1e-9);
      EXPECT_LE(col, r.x + r.width + 1e-9);
      EXPECT_GE(row, r.y - 1e-9);
      EXPECT_LE(row, r.y + r.height + 1e-9);
    }
  }
}

TEST(BoxPly, RoundTripKeepsGeometryInMillimetres) {
  const BoxMesh mesh = make_box_mesh(kSize, make_box_texture_layout(kSize));
  const std::string path = ::testing::TempDir() + "/box_roundtrip.ply";
  ASSERT_TRUE(write_box_ply(mesh, path, "box_texture.png").ok());
  BoxMesh back;
  const Status s = read_box_ply(path, &back);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(back.positions_m.size(), mesh.positions_m.size());
  for (size_t i = 0; i < mesh.positions_m.size(); ++i) {
    EXPECT_TRUE(back.positions_m[i].isApprox(mesh.positions_m[i], 1e-6));
    EXPECT_LT((back.uv[i] - mesh.uv[i]).norm(), 1e-5);
  }
  std::remove(path.c_str());
}

TEST(ShippedAssets, MatchTheGenerator) {
  BoxMesh shipped;
  const Status s = read_box_ply(pushflow::asset_path("obj_000001.ply"), &shipped);
  ASSERT_TRUE(s.ok()) << s.message();
  const BoxTextureLayout layout = make_box_texture_layout(kSize);
  const BoxMesh generated = make_box_mesh(kSize, layout);
  ASSERT_EQ(shipped.positions_m.size(), generated.positions_m.size());
  for (size_t i = 0; i < generated.positions_m.size(); ++i) {
    EXPECT_TRUE(shipped.positions_m[i].isApprox(generated.positions_m[i], 1e-6)) << i;
    EXPECT_TRUE(shipped.normals[i].isApprox(generated.normals[i], 1e-6)) << i;
    EXPECT_LT((shipped.uv[i] - generated.uv[i]).norm(), 1e-5) << i;
  }
  const cv::Mat texture = cv::imread(pushflow::asset_path("box_texture.png"));
  ASSERT_FALSE(texture.empty());
  EXPECT_EQ(texture.cols, layout.width_px);
  EXPECT_EQ(texture.rows, layout.height_px);
}

TEST(BoxPly, MissingFileIsAnErrorNamingThePath) {
  BoxMesh mesh;
  const Status s = read_box_ply("/nonexistent/obj_000001.ply", &mesh);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/obj_000001.ply"), std::string::npos) << s.message();
}

TEST(BoxPly, AFolderIsAnErrorSayingSo) {
  BoxMesh mesh;
  const std::string folder = ::testing::TempDir();
  const Status s = read_box_ply(folder, &mesh);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "object model file '" + folder + "': is a folder, not a file");
}

TEST(BoxPly, RejectsAMeshWithoutTextureCoordinates) {

  const std::string path = ::testing::TempDir() + "/box_no_uv.ply";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "property float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
             "property list uchar int vertex_indices\nend_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n",
             f);
  std::fclose(f);
  BoxMesh mesh;
  const Status s = read_box_ply(path, &mesh);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("texture coordinates"), std::string::npos) << s.message();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace pushflow::sim
