#pragma once
// The model file of an Ensemble (".pnn"): a small binary file, little-endian, in this order:
//
//   char[8]  magic "PFPNN\0\0\0"
//   u32      format version (1)
//   u32      feature rows (11) and u32 target rows (6), see push_features.h
//   u32      members E
//   u32      hidden layers L, then u32[L] their widths
//   u32      activation: 0 relu, 1 tanh, 2 silu
//   u32      note length n, then char[n] note (free text: how the model was trained)
//   f32[11]  input mean,  f32[11] input std
//   f32[6]   target mean, f32[6]  target std
//   E times: f32[6] max_logvar, f32[6] min_logvar, then for each of the L + 1 layers
//            f32[rows * cols] weights (row-major, rows = outputs) and f32[rows] biases
//   char[4]  "END\0"
//
// Loading checks every count against sane limits, every value for finiteness, and that nothing is missing or left
// over, and says what is wrong and where.

#include "pnn/ensemble.h"

#include <pushflow/status.h>

#include <string>

namespace pushflow::pnn {

inline constexpr uint32_t kModelFileVersion = 1;

Status save_model(const Ensemble& model, const std::string& path);
Status load_model(const std::string& path, Ensemble* model);

}  // namespace pushflow::pnn
