#pragma once
// The `rollout` output of the mppi node: the optimized plan and the states it is expected to produce, for plots.
// Travels as a C++ struct; its codec (for recording) is a flat little-endian float dump:
//   u32 H, f32 dt_s, f32 cost, f32[2 * H] controls (column by column), f32[11 * (H + 1)] states (column by column).

#include <pnn/push_features.h>
#include <pushflow/port_type.h>

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <string>

namespace pushflow::mppi {

struct PlannedRollout {
  float dt_s = 0.1f;
  float cost = 0;                // the best sampled cost of the iteration
  Eigen::Matrix2Xf controls;     // 2 x H, [v, w] per step
  pnn::StateBatch states;        // 11 x (H + 1), PushState rows; column 0 is the state the plan starts from
};

}  // namespace pushflow::mppi

template <>
struct pushflow::PortTraits<pushflow::mppi::PlannedRollout> {
  static std::string name() { return "pushflow.mppi.PlannedRollout"; }
  static bool encode(const pushflow::mppi::PlannedRollout& v, std::string* bytes) {
    const uint32_t h = static_cast<uint32_t>(v.controls.cols());
    if (v.states.cols() != static_cast<Eigen::Index>(h) + 1) return false;
    bytes->clear();
    auto put = [bytes](const void* p, size_t n) { bytes->append(static_cast<const char*>(p), n); };
    put(&h, sizeof h);
    put(&v.dt_s, sizeof v.dt_s);
    put(&v.cost, sizeof v.cost);
    put(v.controls.data(), sizeof(float) * static_cast<size_t>(v.controls.size()));
    put(v.states.data(), sizeof(float) * static_cast<size_t>(v.states.size()));
    return true;
  }
  static bool decode(const std::string& bytes, pushflow::mppi::PlannedRollout* v) {
    uint32_t h = 0;
    if (bytes.size() < sizeof h + 2 * sizeof(float)) return false;
    std::memcpy(&h, bytes.data(), sizeof h);
    const size_t expected = sizeof h + sizeof(float) * (2 + 2 * size_t{h} + 11 * (size_t{h} + 1));
    if (h > 100000 || bytes.size() != expected) return false;
    const char* p = bytes.data() + sizeof h;
    std::memcpy(&v->dt_s, p, sizeof(float));
    std::memcpy(&v->cost, p + sizeof(float), sizeof(float));
    p += 2 * sizeof(float);
    v->controls.resize(2, h);
    std::memcpy(v->controls.data(), p, sizeof(float) * 2 * h);
    p += sizeof(float) * 2 * h;
    v->states.resize(11, h + 1);
    std::memcpy(v->states.data(), p, sizeof(float) * 11 * (size_t{h} + 1));
    return true;
  }
};
