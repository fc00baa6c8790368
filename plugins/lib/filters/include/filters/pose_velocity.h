#pragma once
// The velocities of a differential-drive robot from its planar pose stream, by finite differences between the
// newest pose and the newest one at least window_s older (the oldest there is, early in the stream): v is the
// displacement along the current heading and w the heading's change (wrapped to [-pi, pi)), each divided by the
// time between the two poses.
//
// A window rather than the last two poses: a motion-capture stream at 100-120 Hz moves about a millimetre between
// samples, about its own noise, so one step's difference is mostly noise. The estimate lags the motion by about
// window_s / 2; a tracking filter (planar_pose_filter.h) does better where its model fits.
//
// Inputs: poses in one frame (usually W) with strictly increasing stamps. Outputs: (v m/s, w rad/s) at the newest
// pose; zero until a second pose came.

#include <pushflow/planar_pose.h>

#include <cstdint>
#include <deque>

namespace pushflow::filters {

struct PlanarVelocity {
  double v_mps = 0;     // along the heading at the newest pose
  double w_radps = 0;   // heading rate, counter-clockwise
};

class PoseVelocity {
 public:
  // window_s > 0.
  explicit PoseVelocity(double window_s);

  // Adds the pose at stamp t_ns. Returns false, and leaves the estimate as it was, when t_ns is not after the
  // newest pose's stamp.
  bool add(int64_t t_ns, const PlanarPose& pose);
  // The velocity at the newest pose; zero before the second pose.
  PlanarVelocity velocity() const;
  // Forgets every pose (e.g. after a gap in the stream).
  void reset() { poses_.clear(); }
  size_t size() const { return poses_.size(); }

 private:
  struct Stamped {
    int64_t t_ns;
    PlanarPose pose;
  };
  int64_t window_ns_;
  std::deque<Stamped> poses_;  // oldest first; the front is the one the differences are taken from
};

}  // namespace pushflow::filters
