#pragma once
// The frame-invariant encoding of the pushing problem for the object dynamics model.
//
// The world frame carries no information about how a box responds to a push, so the network never sees world
// coordinates. Everything is expressed in the robot frame R at time t:
//
//   features (kFeatureDim = 11 rows):
//     0,1  object position in R              [m]
//     2,3  sin, cos of (object yaw - robot yaw)
//     4,5  object velocity in R               [m/s]
//     6    object yaw rate                    [rad/s]
//     7,8  robot forward and yaw velocity     [m/s, rad/s]
//     9,10 command v, w applied during [t, t + dt)
//
//   targets (kTargetDim = 6 rows), the change of the object state over one step, in R at time t:
//     0,1  position change                    [m]
//     2    yaw change, wrapped to (-pi, pi]   [rad]
//     3,4  velocity change                    [m/s]
//     5    yaw-rate change                    [rad/s]
//
// All batches are column-major matrices with one column per sample.

#include <Eigen/Core>

namespace pushflow::pnn {

// Rows of an 11-D pushing-state column (msg::PushState order; all in W, robot v/w in R).
enum StateRow : int {
  kRobotX = 0, kRobotY, kRobotTheta, kRobotV, kRobotW,
  kObjectX, kObjectY, kObjectTheta, kObjectVx, kObjectVy, kObjectOmega
};
// Rows of a 6-D object-state column: the last six rows of a state.
enum ObjectRow : int { kX = 0, kY, kTheta, kVx, kVy, kOmega };

inline constexpr int kStateDim = 11;
inline constexpr int kObjectDim = 6;
inline constexpr int kControlDim = 2;
inline constexpr int kFeatureDim = 11;
inline constexpr int kTargetDim = 6;

using StateBatch = Eigen::Matrix<float, kStateDim, Eigen::Dynamic>;
using ObjectBatch = Eigen::Matrix<float, kObjectDim, Eigen::Dynamic>;
using ControlBatch = Eigen::Matrix<float, kControlDim, Eigen::Dynamic>;

// Inputs: states (11 x N), controls (2 x N). Output: features (11 x N), resized as needed.
void encode_features(const StateBatch& states, const ControlBatch& controls, Eigen::MatrixXf* features);

// The training target for the step states -> next_states (both 11 x N). Output: targets (6 x N).
void encode_targets(const StateBatch& states, const StateBatch& next_states, Eigen::MatrixXf* targets);

// Inverse of encode_targets: applies the one-step changes `targets` (6 x N, physical units, R frame of `states`) to
// the object part of `states`. Output: next object states in W (6 x N).
void apply_targets(const StateBatch& states, const Eigen::MatrixXf& targets, ObjectBatch* next_objects);

}  // namespace pushflow::pnn
