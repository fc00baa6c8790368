#include "surface_codes/code_map_decoder.h"

namespace pushflow::surface_codes {

pushflow::Status decode_code_map(const std::vector<cv::Mat>& channels, const RoiGeometry& roi, const CodeBook& book,
                                 const CodeMapDecodeOptions& options, pushflow::msg::Correspondences* out,
                                 CodeMapDecodeStats* stats) {
  const int levels = book.levels();
  PF_CHECK(static_cast<int>(channels.size()) == levels + 1)
      << "code map has " << channels.size() << " channels, the code book needs " << levels + 1
      << " (mask + " << levels << " bits)";
  const cv::Size map_size = channels[0].size();
  PF_CHECK(map_size.width == map_size.height && map_size.width > 0)
      << "code map must be square, is " << map_size.width << " x " << map_size.height;
  for (size_t c = 0; c < channels.size(); ++c) {
    PF_CHECK(channels[c].type() == CV_32FC1 && channels[c].size() == map_size)
        << "code map channel " << c << " must be CV_32FC1 of " << map_size.width << " x " << map_size.height;
  }
  PF_CHECK(roi.size > 0 && roi.scale > 0) << "RoI geometry is empty";

  CodeMapDecodeStats counted;
  out->clear_pair();
  out->set_cell_px(roi.scale * roi.size / map_size.width);
  std::vector<const float*> rows(channels.size());
  for (int row = 0; row < map_size.height; ++row) {
    for (size_t c = 0; c < channels.size(); ++c) rows[c] = channels[c].ptr<float>(row);
    for (int col = 0; col < map_size.width; ++col) {
      if (!(rows[0][col] > options.mask_threshold)) continue;
      ++counted.mask_cells;
      uint32_t class_id = 0;
      for (int level = 1; level <= levels; ++level) {
        class_id = (class_id << 1) | (rows[level][col] > options.bit_threshold ? 1u : 0u);
      }
      if (!book.has_point(class_id)) {
        ++counted.empty_class_cells;
        continue;
      }
      const Eigen::Vector2d uv = roi.map_cell_centre_in_image(col, row, map_size.width);
      const Eigen::Vector3f& p = book.point_m(class_id);
      pushflow::msg::Correspondence* pair = out->add_pair();
      pair->set_u(uv.x());
      pair->set_v(uv.y());
      pair->set_x(p.x());
      pair->set_y(p.y());
      pair->set_z(p.z());
      ++counted.pairs;
    }
  }
  if (stats) *stats = counted;
  return pushflow::Status::Ok();
}

}  // namespace pushflow::surface_codes
