#include "object_model/triangle_mesh.h"

#include "object_model/testing_meshes.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>

namespace pushflow::object_model {
namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(PlyReader, ReadsAsciiQuadsInMillimetresAsMetreTriangles) {
  const std::string path = temp_path("box_ascii.ply");
  testing::write_box_ply_mm(path, 490, 330, 365);
  TriangleMesh mesh;
  ASSERT_TRUE(read_ply_mesh(path, 0.001, &mesh).ok());
  EXPECT_EQ(mesh.vertices_m.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);  // 6 quads, each fanned into 2
  EXPECT_NEAR(mesh.max_corner_m().x(), 0.245, 1e-9);
  EXPECT_NEAR(mesh.min_corner_m().y(), -0.165, 1e-9);
  EXPECT_NEAR(mesh.max_corner_m().z(), 0.1825, 1e-9);
  EXPECT_NEAR(mesh.surface_area_m2(), 2 * (0.49 * 0.33 + 0.49 * 0.365 + 0.33 * 0.365), 1e-9);
}

TEST(PlyReader, RefusesAFolderByName) {
  const std::string folder = ::testing::TempDir();
  TriangleMesh mesh;
  const Status s = read_ply_mesh(folder, 0.001, &mesh);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "PLY file '" + folder + "': is a folder, not a file");
}

TEST(PlyReader, BoundingBoxCornersFollowTheBitOrder) {

  const TriangleMesh mesh = testing::make_box_mesh(2, 4, 6);
  const auto corners = mesh.bounding_box_corners_m();
  EXPECT_EQ(corners[0], Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(corners[5], Eigen::Vector3d(1, -2, 3));
  EXPECT_EQ(corners[7], Eigen::Vector3d(1, 2, 3));
}

TEST(PlyReader, ReadsBinaryLittleEndianAndSkipsOtherProperties) {
  const std::string path = temp_path("tri_binary.ply");
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty float nx\nproperty uchar red\nelement face 1\n"
         "property list uchar uint vertex_indices\nproperty float quality\nend_header\n";
  auto put = [&out](auto v) { out.write(reinterpret_cast<const char*>(&v), sizeof(v)); };
  const float xyz[3][3] = {{0, 0, 0}, {1000, 0, 0}, {0, 2000, 0}};
  for (const auto& p : xyz) {
    put(p[0]);
    put(p[1]);
    put(p[2]);
    put(0.5f);
    put(static_cast<unsigned char>(200));
  }
  put(static_cast<unsigned char>(3));
  put(0u);
  put(1u);
  put(2u);
  put(7.0f);
  out.close();

  TriangleMesh mesh;
  const pushflow::Status status = read_ply_mesh(path, 0.001, &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(mesh.vertices_m.size(), 3u);
  EXPECT_EQ(mesh.vertices_m[2], Eigen::Vector3d(0, 2, 0));
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_NEAR(mesh.surface_area_m2(), 1.0, 1e-12);
}

TEST(PlyReader, ErrorsNameTheFileAndTheProblem) {
  TriangleMesh mesh;
  pushflow::Status missing = read_ply_mesh(temp_path("does_not_exist.ply"), 0.001, &mesh);
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("does_not_exist.ply"), std::string::npos);

  const std::string big_endian = temp_path("big_endian.ply");
  std::ofstream(big_endian) << "ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n";
  pushflow::Status format = read_ply_mesh(big_endian, 0.001, &mesh);
  EXPECT_FALSE(format.ok());
  EXPECT_NE(format.message().find("binary_big_endian"), std::string::npos);

  const std::string bad_index = temp_path("bad_index.ply");
  std::ofstream(bad_index) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
  pushflow::Status index = read_ply_mesh(bad_index, 0.001, &mesh);
  EXPECT_FALSE(index.ok());
  EXPECT_NE(index.message().find("out of range"), std::string::npos);

  const std::string truncated = temp_path("truncated.ply");
  std::ofstream(truncated) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n0 0 0\n1 0\n";
  EXPECT_FALSE(read_ply_mesh(truncated, 0.001, &mesh).ok());
}

// An element without properties and a huge count made the reader count to 10^11 reading nothing, and a face index
// beyond int's range was cast to int (undefined); both inputs are kept in tests/fuzz/corpus/ply_mesh/regression_*.
TEST(PlyReader, ElementsWithoutPropertiesAreSkippedAndHugeFaceIndicesRefused) {
  const std::string header = "ply\nformat ascii 1.0\nelement padding 100000000000\nelement vertex 3\n"
                             "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string skipped = temp_path("no_properties.ply");
  std::ofstream(skipped) << header << "3 0 1 2\n";
  TriangleMesh mesh;
  const Status s = read_ply_mesh(skipped, 0.001, &mesh);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(mesh.triangles.size(), 1u);

  const std::string huge = temp_path("huge_index.ply");
  std::ofstream(huge) << header << "3 0 1 1e300\n";
  const Status h = read_ply_mesh(huge, 0.001, &mesh);
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.message().find("face #0 has vertex index 1e+300, not an index"), std::string::npos) << h.message();
}

}  // namespace
}  // namespace pushflow::object_model
