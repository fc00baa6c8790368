#pragma once
// Where a Region of Interest lies in its image, and where the cells of a network output map over it lie.
//
// Pixel convention (OpenCV's, and the one K projects into): integer coordinates are pixel centres, so pixel
// (col c, row r) covers the continuous square [c - 0.5, c + 0.5) x [r - 0.5, r + 0.5).
//
// A RoI is a square crop resized to size x size pixels. Its geometry is the affine map
//     image pixel = (x0, y0) + roi pixel * scale
// applied to pixel-centre coordinates, so (x0, y0) is the image position of the *centre* of RoI pixel (0, 0), and
// the RoI covers the image square [x0 - scale / 2, x0 - scale / 2 + size * scale) (and likewise in y).
//
// An output map of map_size x map_size cells over the RoI (ZebraPose: 128 over 256) has stride
// s = size / map_size RoI pixels per cell: cell (i, j) covers RoI pixels [s i, s i + s) in each axis, i.e. the
// continuous RoI interval [s i - 0.5, s i + s - 0.5), whose centre is s i + (s - 1) / 2 (2 i + 0.5 for s = 2).

#include <pushflow/messages.pb.h>
#include <pushflow/status.h>

#include <Eigen/Core>

namespace pushflow::roi {

struct RoiGeometry {
  double x0 = 0;     // image x of the centre of RoI pixel (0, 0)
  double y0 = 0;     // image y of the centre of RoI pixel (0, 0)
  double scale = 1;  // image pixels per RoI pixel
  int size = 0;      // the RoI is size x size pixels

  // The RoI whose pixels exactly tile the image square with top-left edge (left, top) and side `side_px`.
  static RoiGeometry from_square(double left, double top, double side_px, int size);

  // Checks valid, a positive size and a positive finite scale; the message's status says why an invalid one is.
  static pushflow::Status from_msg(const pushflow::msg::Roi& roi, RoiGeometry* geometry);
  // Fills x0, y0, scale, size and sets valid; leaves header and status alone.
  void to_msg(pushflow::msg::Roi* roi) const;

  Eigen::Vector2d to_image(const Eigen::Vector2d& roi_px) const {
    return {x0 + scale * roi_px.x(), y0 + scale * roi_px.y()};
  }
  Eigen::Vector2d to_roi(const Eigen::Vector2d& image_px) const {
    return {(image_px.x() - x0) / scale, (image_px.y() - y0) / scale};
  }
  // Image position of the centre of cell (col, row) of a map_size x map_size map over this RoI.
  Eigen::Vector2d map_cell_centre_in_image(int col, int row, int map_size) const;

  double left_edge() const { return x0 - 0.5 * scale; }
  double top_edge() const { return y0 - 0.5 * scale; }
  double side_px() const { return size * scale; }
};

}  // namespace pushflow::roi
