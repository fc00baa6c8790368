#pragma once
// Rejects correspondence sets from which no pose can be recovered, before RANSAC wastes its iterations on them.

#include "pnp_solver/correspondence_set.h"

#include <string>

namespace pushflow::pnp_solver {

// True when every coordinate is finite; otherwise false and *reason names the first bad pair.
bool all_finite(const CorrespondenceSet& points, std::string* reason);

// False (with *reason) when the object points coincide or lie on one line, or the image points coincide or lie on
// one line (which happens when the camera centre is in the plane of coplanar object points): no unique pose exists.
bool is_well_conditioned(const CorrespondenceSet& points, std::string* reason);

}  // namespace pushflow::pnp_solver
