#include "roi/roi_geometry.h"

#include <gtest/gtest.h>

namespace pushflow::roi {
namespace {

TEST(RoiGeometry, SquareEdgesMapToTheOuterEdgesOfTheRoiPixels) {
  // A 512-pixel square at (100, 50) shown as 256 pixels: 2 image pixels per RoI pixel.
  const RoiGeometry g = RoiGeometry::from_square(100.0, 50.0, 512.0, 256);
  EXPECT_DOUBLE_EQ(g.scale, 2.0);
  // The square's left edge (image x = 100) is the left edge of RoI pixel 0, which is RoI coordinate -0.5.
  EXPECT_DOUBLE_EQ(g.to_image({-0.5, -0.5}).x(), 100.0);
  EXPECT_DOUBLE_EQ(g.to_image({-0.5, -0.5}).y(), 50.0);
  EXPECT_DOUBLE_EQ(g.to_image({255.5, 255.5}).x(), 612.0);
  EXPECT_DOUBLE_EQ(g.x0, 101.0);
  EXPECT_DOUBLE_EQ(g.left_edge(), 100.0);
  EXPECT_DOUBLE_EQ(g.side_px(), 512.0);
  EXPECT_TRUE(g.to_roi(g.to_image({17.25, 3.5})).isApprox(Eigen::Vector2d(17.25, 3.5)));
}

TEST(RoiGeometry, MapCellCentresForStrideTwo) {
  // The RoI is image pixels 0..255 themselves (their outer edge starts at -0.5): RoI pixel = image pixel.
  const RoiGeometry g = RoiGeometry::from_square(-0.5, -0.5, 256.0, 256);
  EXPECT_DOUBLE_EQ(g.x0, 0.0);
  EXPECT_DOUBLE_EQ(g.scale, 1.0);
  // Cell 0 of a 128 map covers pixels 0 and 1, i.e. [-0.5, 1.5): centre 0.5.
  EXPECT_DOUBLE_EQ(g.map_cell_centre_in_image(0, 0, 128).x(), 0.5);
  // Cell (10, 3) covers pixels 20, 21 and rows 6, 7: centre (20.5, 6.5).
  EXPECT_DOUBLE_EQ(g.map_cell_centre_in_image(10, 3, 128).x(), 20.5);
  EXPECT_DOUBLE_EQ(g.map_cell_centre_in_image(10, 3, 128).y(), 6.5);
  // With 2 image pixels per RoI pixel, cell (10, 3) covers image pixels 40..43: centre 41.5.
  const RoiGeometry zoomed = RoiGeometry::from_square(-0.5, -0.5, 512.0, 256);
  EXPECT_DOUBLE_EQ(zoomed.map_cell_centre_in_image(10, 3, 128).x(), 41.5);
  EXPECT_DOUBLE_EQ(zoomed.map_cell_centre_in_image(10, 3, 128).y(), 13.5);
  // A map as large as the RoI has its cells on the RoI pixel centres.
  EXPECT_DOUBLE_EQ(g.map_cell_centre_in_image(10, 3, 256).x(), g.to_image({10, 3}).x());
}

TEST(RoiGeometry, MessageRoundTripAndChecks) {
  const RoiGeometry g = RoiGeometry::from_square(10.0, 20.0, 300.0, 256);
  pushflow::msg::Roi msg;
  g.to_msg(&msg);
  EXPECT_TRUE(msg.valid());
  RoiGeometry back;
  ASSERT_TRUE(RoiGeometry::from_msg(msg, &back).ok());
  EXPECT_DOUBLE_EQ(back.x0, g.x0);
  EXPECT_DOUBLE_EQ(back.scale, g.scale);
  EXPECT_EQ(back.size, 256);

  msg.set_valid(false);
  msg.set_status("object behind the camera");
  const pushflow::Status invalid = RoiGeometry::from_msg(msg, &back);
  EXPECT_FALSE(invalid.ok());
  EXPECT_NE(invalid.message().find("behind the camera"), std::string::npos);
  msg.set_valid(true);
  msg.set_scale(0);
  EXPECT_FALSE(RoiGeometry::from_msg(msg, &back).ok());
}

}  // namespace
}  // namespace pushflow::roi
