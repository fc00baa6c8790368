#pragma once
// Propagates a batch of pushing states one step through the ensemble, the way PETS does:
//
//   kMean   one particle per sample; every member predicts, and the next state applies the mean of the members'
//           mean changes (deterministic).
//   kTs1    E particles per sample; particle slot k always uses member k and draws its change from that member's
//           Gaussian ("trajectory sampling", each particle keeps its bootstrap).
//   kTsInf  E particles per sample; at every step each sample's particles are dealt to the members in a fresh random
//           order, and changes are drawn from the Gaussians.
//
// Particles are the columns of a StateBatch: particle (slot k, sample s) is column k * num_samples + s, so every
// member's batch is a block of num_samples columns and goes through one GEMM per layer.

#include "pnn/ensemble.h"
#include "pnn/normal_sampler.h"
#include "pnn/push_features.h"

#include <string>
#include <vector>

namespace pushflow::pnn {

enum class Propagation { kMean, kTs1, kTsInf };
const char* to_string(Propagation p);
// Parses "mean", "ts1" or "tsinf"; returns false for anything else.
bool parse_propagation(const std::string& name, Propagation* p);

class ObjectPropagator {
 public:
  // `model` must outlive the propagator.
  ObjectPropagator(const Ensemble* model, Propagation mode, uint64_t seed = 1);

  Propagation mode() const { return mode_; }
  int particles_per_sample() const { return mode_ == Propagation::kMean ? 1 : model_->num_members(); }

  // Inputs: states (11 x P) and controls (2 x P), P = num_samples * particles_per_sample().
  // Outputs: next_objects (6 x P), the object part of the next state in W; position_spread (num_samples), the
  // ensemble disagreement in m^2: the variance of the next object position across members (kMean) or across the
  // sample's particles (sampling modes), summed over x and y.
  void step(const StateBatch& states, const ControlBatch& controls, int num_samples, ObjectBatch* next_objects,
            Eigen::VectorXf* position_spread);

 private:
  void step_mean(int num_samples, Eigen::VectorXf* position_spread);
  void step_sampled(int num_samples, Eigen::VectorXf* position_spread);

  const Ensemble* model_;
  Propagation mode_;
  NormalSampler sampler_;
  // Scratch, reused between steps.
  Eigen::MatrixXf features_, member_features_, mean_, variance_, noise_, targets_;
  std::vector<Eigen::MatrixXf> member_positions_;  // kMean: each member's predicted position change
  std::vector<int> column_of_;  // kTsInf: particle column handled by (member e, sample s) at e * S + s
  PredictScratch predict_scratch_;
  ObjectBatch next_;
};

}  // namespace pushflow::pnn
