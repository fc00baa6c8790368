#pragma once
// The prediction the predictor node emits (thesis eq. 1-2): the ensemble-mean object state one step ahead, lifted
// to a 6-DoF pose with the height (and the tilt) of the last estimate.

#include <pnn/ensemble.h>
#include <pnn/propagator.h>

#include <Eigen/Geometry>

namespace pushflow::predictor {

// Inputs: the model, the current state, the command applied during the next step.
// Output: the object state [x, y, theta, vx, vy, omega] (W) after one step, ensemble mean.
Eigen::Matrix<float, pnn::kObjectDim, 1> predict_object(const pnn::Ensemble& model,
                                                        const Eigen::Matrix<float, pnn::kStateDim, 1>& state,
                                                        const Eigen::Vector2f& command);

// T_W_O from a planar prediction: yaw and x, y from the prediction, z and the tilt (roll, pitch) from the last
// estimate T_W_O_estimate (eq. 2; the thesis lifts only z, the tilt is kept for boxes resting on a slope).
Eigen::Isometry3d lift_to_pose(double x_m, double y_m, double yaw_rad, const Eigen::Isometry3d& T_W_O_estimate);

}  // namespace pushflow::predictor
