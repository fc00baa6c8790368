#pragma once
// Draws the cardboard texture of the moving box: brown board with fibre noise and corrugation, printed marks that
// differ on every face (so a pose estimator can tell the faces apart), handle holes on the short faces and a band of
// packing tape over the top seam. Deterministic for a given seed.

#include <sim/box_model.h>

#include <opencv2/core.hpp>

#include <cstdint>

namespace pushflow::sim {

// Returns a CV_8UC3 image in BGR order (ready for cv::imwrite) laid out as `layout` says.
cv::Mat draw_box_texture(const BoxTextureLayout& layout, uint64_t seed);

}  // namespace pushflow::sim
