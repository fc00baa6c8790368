#pragma once
// Corrupted content: what a broken camera or motion-capture link delivers. Each returns a new payload and leaves
// its input alone (packets are shared between consumers).

#include "fault_plan.h"

#include <pushflow/image.h>
#include <pushflow/messages.pb.h>

namespace pushflow::fault_injector {

// Every pixel 0, same size and type.
ImageFrame black_frame(const ImageFrame& in);
// `blocks` squares of side ratio * min(width, height) at random places, filled with uniform noise over the full
// range of the pixel type (8-bit) or [0, 1) (float).
ImageFrame noise_blocks(const ImageFrame& in, int blocks, double ratio, Rng& rng);
// One of the seven numbers (x, y, z, qw, qx, qy, qz) replaced by NaN.
msg::Pose nan_pose(const msg::Pose& in, Rng& rng);
// The quaternion scaled to a length of 0.5..0.83 or 1.2..2 (far outside any tolerance of a unit quaternion).
msg::Pose non_unit_quaternion(const msg::Pose& in, Rng& rng);

}  // namespace pushflow::fault_injector
