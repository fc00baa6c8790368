#pragma once
// The model file of an Ensemble (".pnn"): a small binary file, little-endian, in this order:
//
//   char[8]  magic "PFPNN\0\0\0"
//   u32      format version (2; version 1 files, without step_s, are read too)
//   u32      feature rows (11) and u32 target rows (6), see push_features.h
//   u32      members E
//   u32      hidden layers L, then u32[L] their widths
//   u32      activation: 0 relu, 1 tanh, 2 silu
//   u32      note length n, then char[n] note (free text: how the model was trained)
//   f64      step_s: the control step the model was trained at, s (version 2 on; 0 = not recorded)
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

inline constexpr uint32_t kModelFileVersion = 2;  // what save_model writes

Status save_model(const Ensemble& model, const std::string& path);
Status load_model(const std::string& path, Ensemble* model);

// The model a node steps at `dt_s`: resolves `model_param` (an asset path, pushflow/assets.h) into *resolved_path,
// loads it, and checks that a model recording its training step was trained at `dt_s` (within 1 us). Errors name
// the parameter: "parameter model: ..." when the file cannot be read, "parameter dt_s is 0.05 s, but the model P was
// trained at a step of 0.1 s" for another step. A version 1 file records no step (model->step_s == 0): nothing to
// check, which the caller should say.
Status load_model_for_step(const std::string& model_param, double dt_s, Ensemble* model, std::string* resolved_path);

}  // namespace pushflow::pnn
