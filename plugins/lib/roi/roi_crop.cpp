#include "roi/roi_crop.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__AVX512BW__)
#include <immintrin.h>
#endif

namespace pushflow::roi {
namespace {

// Sample positions are quantised to 1/64 pixel (cv::warpAffine: 1/32), so every weight fits a signed byte.
constexpr int kWeightBits = 6;
constexpr int kOne = 1 << kWeightBits;
constexpr int kBlock = 32;    // RoI values per SIMD step (64 bytes of pairs of taps)
constexpr int kWindow = 128;  // bytes of a row one SIMD step can pick its taps from

// Where RoI pixel k samples along one axis: image pixel tap[k] with weight kOne - weight[k] and tap[k] + 1 with
// weight[k] (< kOne), for the position origin + scale * k.
struct AxisTaps {
  std::vector<int> tap;
  std::vector<int> weight;
};

AxisTaps axis_taps(double origin, double scale, int size) {
  AxisTaps taps;
  taps.tap.resize(size);
  taps.weight.resize(size);
  for (int k = 0; k < size; ++k) {
    const double position = origin + scale * k;
    const double floor = std::floor(position);
    int tap = static_cast<int>(floor);
    int weight = static_cast<int>(std::lround((position - floor) * kOne));
    if (weight == kOne) ++tap, weight = 0;
    taps.tap[k] = tap;
    taps.weight[k] = weight;
  }
  return taps;
}

// One row of RoI values blended from two rows of horizontal sums (weights kOne - wy and wy), rounded to 8 bits. The
// blend is h0 + round((h1 - h0) * wy / kOne) in 16-bit arithmetic, the same in the SIMD and the scalar code.
void blend_rows(const int16_t* upper, const int16_t* lower, int wy, int width, uint8_t* dst) {
  const int16_t factor = static_cast<int16_t>(wy << (15 - kWeightBits));  // wy / kOne in Q15
  int e = 0;
#if defined(__AVX512BW__)
  const __m512i f = _mm512_set1_epi16(factor);
  const __m512i half = _mm512_set1_epi16(kOne / 2);
  for (; e + kBlock <= width; e += kBlock) {
    const __m512i h0 = _mm512_loadu_si512(upper + e);
    const __m512i h1 = _mm512_loadu_si512(lower + e);
    const __m512i v = _mm512_add_epi16(h0, _mm512_mulhrs_epi16(_mm512_sub_epi16(h1, h0), f));
    const __m512i rounded = _mm512_srli_epi16(_mm512_add_epi16(v, half), kWeightBits);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + e), _mm512_cvtepi16_epi8(rounded));
  }
#endif
  for (; e < width; ++e) {
    const int d = lower[e] - upper[e];
    const int v = upper[e] + ((d * factor + (1 << 14)) >> 15);
    dst[e] = static_cast<uint8_t>((v + kOne / 2) >> kWeightBits);
  }
}

// The bilinear crop of an 8-bit image of `cn` channels, separable: each image row the RoI needs is resampled along
// x once (16-bit sums of weight kOne), then every RoI row blends two of those. Image pixels outside the frame are
// `pad`.
cv::Mat crop_roi_8u(const cv::Mat& image, const RoiGeometry& roi, uint8_t pad) {
  const int cn = image.channels();
  const int size = roi.size;
  const int width = size * cn;  // values per RoI row
  const AxisTaps xs = axis_taps(roi.x0, roi.scale, size);
  const AxisTaps ys = axis_taps(roi.y0, roi.scale, size);

  // The image columns the RoI reads, [first, last], are copied into `row` (pad outside the frame), with a SIMD
  // window's worth of slack after them.
  const int first = xs.tap.front(), last = xs.tap.back() + 1;
  const int span = last - first + 1;
  std::vector<uint8_t> row(static_cast<size_t>(span) * cn + kWindow, pad);
  const int inside_begin = std::clamp(-first, 0, span);                  // relative to first
  const int inside_end = std::clamp(image.cols - first, inside_begin, span);

  // Per RoI value e = k * cn + c: its left tap's offset in `row` and its right weight.
  std::vector<int> offset(width), weight(width);
  for (int k = 0; k < size; ++k) {
    for (int c = 0; c < cn; ++c) {
      offset[k * cn + c] = (xs.tap[k] - first) * cn + c;
      weight[k * cn + c] = xs.weight[k];
    }
  }
  const int blocks = width / kBlock;
#if defined(__AVX512BW__) && defined(__AVX512VBMI__)
  // Per block of kBlock values: the kWindow bytes of `row` from `base` hold all its taps; `index` picks them as
  // (left, right) byte pairs and `weights` holds the matching (kOne - w, w) pairs, for one vpermt2b + vpmaddubsw.
  // A block whose taps spread wider (a RoI scale above about 3.5: sides over ~900 pixels) takes the scalar loop.
  std::vector<int> base(blocks);
  std::vector<uint8_t> simd(blocks);
  std::vector<uint8_t> index(static_cast<size_t>(blocks) * 2 * kBlock);
  std::vector<int8_t> weights(static_cast<size_t>(blocks) * 2 * kBlock);
  for (int b = 0; b < blocks; ++b) {
    const int e0 = b * kBlock;
    base[b] = offset[e0] - (offset[e0] % cn);
    simd[b] = offset[e0 + kBlock - 1] + cn - base[b] < kWindow;
    for (int i = 0; i < kBlock && simd[b]; ++i) {
      index[2 * (e0 + i)] = static_cast<uint8_t>(offset[e0 + i] - base[b]);
      index[2 * (e0 + i) + 1] = static_cast<uint8_t>(offset[e0 + i] + cn - base[b]);
      weights[2 * (e0 + i)] = static_cast<int8_t>(kOne - weight[e0 + i]);
      weights[2 * (e0 + i) + 1] = static_cast<int8_t>(weight[e0 + i]);
    }
  }
#endif

  // Image row y resampled along x (the pad value's sums for rows outside the frame).
  const auto resample_row = [&](int y, int16_t* out) {
    if (y < 0 || y >= image.rows) {
      std::fill(out, out + width, static_cast<int16_t>(pad * kOne));
      return;
    }
    if (inside_end > inside_begin) {
      std::memcpy(row.data() + static_cast<size_t>(inside_begin) * cn,
                  image.ptr<uint8_t>(y) + static_cast<ptrdiff_t>(first + inside_begin) * cn,
                  static_cast<size_t>(inside_end - inside_begin) * cn);
    }
    const uint8_t* src = row.data();
    const auto scalar = [&](int begin, int end) {
      for (int e = begin; e < end; ++e) {
        out[e] = static_cast<int16_t>(src[offset[e]] * (kOne - weight[e]) + src[offset[e] + cn] * weight[e]);
      }
    };
    for (int b = 0; b < blocks; ++b) {
#if defined(__AVX512BW__) && defined(__AVX512VBMI__)
      if (simd[b]) {
        const __m512i low = _mm512_loadu_si512(src + base[b]);
        const __m512i high = _mm512_loadu_si512(src + base[b] + 64);
        const __m512i taps = _mm512_permutex2var_epi8(low, _mm512_loadu_si512(index.data() + 2 * b * kBlock), high);
        const __m512i sums = _mm512_maddubs_epi16(taps, _mm512_loadu_si512(weights.data() + 2 * b * kBlock));
        _mm512_storeu_si512(out + b * kBlock, sums);
        continue;
      }
#endif
      scalar(b * kBlock, (b + 1) * kBlock);
    }
    scalar(blocks * kBlock, width);
  };

  cv::Mat out(size, size, image.type());
  std::vector<int16_t> sums(2 * static_cast<size_t>(width));
  int16_t* upper = sums.data();
  int16_t* lower = sums.data() + width;
  int upper_y = ys.tap.front() - 2;  // the image rows held in upper and lower are upper_y and upper_y + 1
  for (int i = 0; i < size; ++i) {
    const int y = ys.tap[i];
    if (y == upper_y + 1) {
      std::swap(upper, lower);
      resample_row(y + 1, lower);
    } else if (y != upper_y) {
      resample_row(y, upper);
      resample_row(y + 1, lower);
    }
    upper_y = y;
    blend_rows(upper, lower, ys.weight[i], width, out.ptr<uint8_t>(i));
  }
  return out;
}

}  // namespace

cv::Mat crop_roi(const cv::Mat& image, const RoiGeometry& roi, double pad_value) {
  const bool fast = image.depth() == CV_8U && !image.empty() && roi.size >= 1 && std::isfinite(roi.x0) &&
                    std::isfinite(roi.y0) && std::isfinite(roi.scale) && roi.scale > 0 &&
                    std::abs(roi.x0) < 1e6 && std::abs(roi.y0) < 1e6 && roi.scale * roi.size < 1e6;
  if (!fast) return crop_roi_warp(image, roi, pad_value);
  return crop_roi_8u(image, roi, cv::saturate_cast<uint8_t>(pad_value));
}

cv::Mat crop_roi_warp(const cv::Mat& image, const RoiGeometry& roi, double pad_value) {
  // With WARP_INVERSE_MAP the matrix maps destination (RoI) pixels to source (image) pixels, both in OpenCV's
  // pixel-centre coordinates: exactly image = (x0, y0) + roi * scale.
  const cv::Matx23d roi_to_image(roi.scale, 0.0, roi.x0, 0.0, roi.scale, roi.y0);
  cv::Mat out;
  cv::warpAffine(image, out, roi_to_image, cv::Size(roi.size, roi.size), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar::all(pad_value));
  return out;
}

}  // namespace pushflow::roi
