#include "surface_codes/code_book.h"
#include "surface_codes/code_builder.h"
#include "surface_codes/surface_sampling.h"

#include "object_model/testing_meshes.h"

#include <pushflow/assets.h>

#include <gtest/gtest.h>

#include <fstream>

namespace pushflow::surface_codes {
namespace {

struct BuiltCodes {
  std::vector<Eigen::Vector3f> points;
  std::vector<uint32_t> classes;
  CodeBook book;
};

BuiltCodes build_box_codes(int levels, int64_t num_points) {
  BuiltCodes b;
  b.points = sample_surface_points(object_model::testing::make_box_mesh(0.49, 0.33, 0.365), num_points, 11);
  b.classes = assign_surface_codes(b.points, {levels, 20});
  b.book = CodeBook::from_assignment(levels, b.points, b.classes, 11);
  return b;
}

TEST(CodeBook, EveryClassHasTheMeanOfItsPoints) {
  const BuiltCodes b = build_box_codes(10, 4 * 1024 + 5);
  ASSERT_EQ(b.book.num_classes(), 1024u);
  EXPECT_EQ(b.book.num_empty_classes(), 0u);
  std::vector<Eigen::Vector3d> sums(1024, Eigen::Vector3d::Zero());
  std::vector<int> counts(1024, 0);
  for (size_t i = 0; i < b.points.size(); ++i) {
    sums[b.classes[i]] += b.points[i].cast<double>();
    ++counts[b.classes[i]];
  }
  for (uint32_t c = 0; c < 1024; ++c) {
    ASSERT_TRUE(b.book.has_point(c)) << c;
    EXPECT_EQ(b.book.point_count(c), static_cast<uint32_t>(counts[c]));
    EXPECT_LT((b.book.point_m(c).cast<double>() - sums[c] / counts[c]).norm(), 1e-6) << c;
  }
}

TEST(CodeBook, LeafPointsLieNearTheSurfaceTheyCameFrom) {
  const BuiltCodes b = build_box_codes(10, 8 * 1024);
  // A leaf of ~1/1024 of 0.92 m^2 is ~3 cm across; its mean lies within a leaf of every point in it.
  for (size_t i = 0; i < b.points.size(); ++i) {
    ASSERT_LT((b.book.point_m(b.classes[i]) - b.points[i]).norm(), 0.06f) << i;
  }
}

TEST(CodeBook, MarksEmptyClassesInsteadOfMappingThemToTheOrigin) {
  const BuiltCodes b = build_box_codes(8, 100);
  EXPECT_EQ(b.book.num_empty_classes(), 256u - 100u);
  uint32_t with_point = 0;
  for (uint32_t c = 0; c < 256; ++c) with_point += b.book.has_point(c);
  EXPECT_EQ(with_point, 100u);
  EXPECT_FALSE(b.book.has_point(256));  // out of range is "no point", not a crash
}

TEST(CodeBook, FileRoundTripIsExact) {
  const BuiltCodes b = build_box_codes(8, 200);
  const std::string path = ::testing::TempDir() + "/round_trip.pfcodes";
  ASSERT_TRUE(b.book.write(path).ok());
  CodeBook read;
  const pushflow::Status status = CodeBook::read(path, &read);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(read.levels(), 8);
  EXPECT_EQ(read.num_source_points(), 200u);
  EXPECT_EQ(read.sampling_seed(), 11u);
  for (uint32_t c = 0; c < 256; ++c) {
    ASSERT_EQ(read.has_point(c), b.book.has_point(c));
    if (read.has_point(c)) {
      EXPECT_EQ(read.point_m(c), b.book.point_m(c));
    }
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<size_t>(in.tellg()), 32u + 16u * 256u);
}

TEST(CodeBook, ReadRejectsForeignAndTruncatedFiles) {
  CodeBook book;
  const std::string foreign = ::testing::TempDir() + "/foreign.pfcodes";
  std::ofstream(foreign) << "this is not a code book, not at all";
  pushflow::Status status = CodeBook::read(foreign, &book);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("foreign.pfcodes"), std::string::npos);

  const BuiltCodes b = build_box_codes(6, 100);
  const std::string path = ::testing::TempDir() + "/truncated.pfcodes";
  ASSERT_TRUE(b.book.write(path).ok());
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size() - 16);
  status = CodeBook::read(path, &book);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("expected"), std::string::npos);
}

TEST(CodeBook, ReadRefusesAFolderByName) {
  CodeBook book;
  const std::string folder = ::testing::TempDir();
  const pushflow::Status status = CodeBook::read(folder, &book);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "code book '" + folder + "': is a folder, not a file");
}

TEST(CodeBook, TruncatedBookIsTheBookOfTheCoarseCodes) {

  const BuiltCodes b = build_box_codes(10, 3000);
  const CodeBook coarse = b.book.truncated(6);
  std::vector<uint32_t> coarse_classes;
  for (uint32_t c : b.classes) coarse_classes.push_back(c >> 4);
  const CodeBook expected = CodeBook::from_assignment(6, b.points, coarse_classes, 11);
  ASSERT_EQ(coarse.num_classes(), 64u);
  for (uint32_t c = 0; c < 64; ++c) {
    ASSERT_EQ(coarse.point_count(c), expected.point_count(c));
    EXPECT_LT((coarse.point_m(c) - expected.point_m(c)).norm(), 1e-5f);
  }
}

}  // namespace
}  // namespace pushflow::surface_codes

namespace pushflow::surface_codes {
namespace {

TEST(ShippedCodeBook, CoversTheShippedBoxWithSixteenFullLevels) {
  CodeBook book;
  const pushflow::Status read = CodeBook::read(pushflow::asset_path("obj_000001.pfcodes"), &book);
  ASSERT_TRUE(read.ok()) << read.message();
  TriangleMesh mesh;
  ASSERT_TRUE(object_model::read_ply_mesh(pushflow::asset_path("obj_000001.ply"), 0.001, &mesh).ok());
  EXPECT_EQ(book.levels(), 16);
  EXPECT_EQ(book.num_empty_classes(), 0u);
  EXPECT_EQ(book.num_source_points(), 4u << 16);
  const Eigen::Vector3f lo = mesh.min_corner_m().cast<float>(), hi = mesh.max_corner_m().cast<float>();
  for (uint32_t c = 0; c < book.num_classes(); ++c) {
    const Eigen::Vector3f& p = book.point_m(c);
    ASSERT_TRUE((p.array() >= lo.array() - 1e-5f).all() && (p.array() <= hi.array() + 1e-5f).all()) << c;
    // Class points sit on the surface, or just inside it where a class straddles an edge.
    const float to_surface = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
    ASSERT_LT(to_surface, 0.004f) << "class " << c << " lies " << to_surface << " m inside the box";
  }
}

}  // namespace
}  // namespace pushflow::surface_codes
