#include "mppi/push_rollout.h"

#include <cmath>

namespace pushflow::mppi {

using pnn::kObjectX;
using pnn::kObjectTheta;
using pnn::kObjectY;
using pnn::kRobotTheta;
using pnn::kRobotX;
using pnn::kRobotY;

Eigen::Vector2f contact_offset_from_state(const PushState& s) {
  const float c = std::cos(s(kRobotTheta)), sn = std::sin(s(kRobotTheta));
  const float dx = s(kObjectX) - s(kRobotX), dy = s(kObjectY) - s(kRobotY);
  return {c * dx + sn * dy, 0.0f};
}

bool push_finished(const PushTask& task, const pnn::StateBatch& planned) {
  const Eigen::VectorXf to_goal =
      (planned.middleRows<2>(kObjectX).colwise() - task.goal_xy_m).colwise().norm().transpose();
  const float now = to_goal(0);
  if (now <= task.stop.goal_tolerance_m) return true;
  return now <= task.stop.give_up_radius_m &&
         to_goal.tail(to_goal.size() - 1).minCoeff() > now - task.stop.min_progress_m;
}

PushRolloutEvaluator::PushRolloutEvaluator(const pnn::Ensemble* model, pnn::Propagation mode, uint64_t seed)
    : model_(model), propagator_(model, mode, seed), mean_propagator_(model, pnn::Propagation::kMean, seed) {}

void PushRolloutEvaluator::evaluate(const std::vector<Eigen::Matrix2Xf>& controls, Eigen::VectorXf* costs) {
  const int samples = static_cast<int>(controls.front().cols());
  const int per_sample = propagator_.particles_per_sample();
  const int particles = samples * per_sample;
  const PushCostWeights& w = task_.weights;
  particles_ = state_.replicate(1, particles);
  particle_costs_.setZero(particles);
  Eigen::VectorXf disagreement = Eigen::VectorXf::Zero(samples);
  for (size_t t = 0; t < controls.size(); ++t) {
    // Particle (slot k, sample s) sits in column k * samples + s, so the controls repeat slot by slot.
    particle_controls_ = controls[t].replicate(1, per_sample);
    propagator_.step(particles_, particle_controls_, samples, &next_objects_, &spread_);
    pnn::step_unicycle(particle_controls_, task_.dt_s, &particles_);
    particles_.bottomRows(pnn::kObjectDim) = next_objects_;

    const auto box_x = particles_.row(kObjectX).array(), box_y = particles_.row(kObjectY).array();
    const Eigen::ArrayXf to_goal =
        ((box_x - task_.goal_xy_m.x()).square() + (box_y - task_.goal_xy_m.y()).square()).sqrt().transpose();
    // Box centre in the robot frame after the step.
    const auto theta = particles_.row(kRobotTheta).array();
    const Eigen::ArrayXf c = theta.cos().transpose(), s = theta.sin().transpose();
    const Eigen::ArrayXf dx = (box_x - particles_.row(kRobotX).array()).transpose();
    const Eigen::ArrayXf dy = (box_y - particles_.row(kRobotY).array()).transpose();
    const Eigen::ArrayXf forward = c * dx + s * dy - task_.contact_offset_m.x();
    const Eigen::ArrayXf lateral =
        ((-s * dx + c * dy - task_.contact_offset_m.y()).abs() - task_.lateral_tolerance_m).max(0.0f);
    const Eigen::ArrayXf effort = particle_controls_.colwise().squaredNorm().transpose().array();
    particle_costs_.array() += w.goal * to_goal + w.contact * (forward.square() + lateral.square()) + w.control * effort;
    if (w.separation > 0) {
      const auto box_theta = particles_.row(kObjectTheta).array();
      for (int p = 0; p < particles; ++p) {
        const float along = c(p) * dx(p) + s(p) * dy(p), across = -s(p) * dx(p) + c(p) * dy(p);
        const float gap = bumper_gap_m(task_.geometry, along, across, box_theta(p) - theta(p));
        if (gap > 0) particle_costs_(p) += w.separation * gap * gap;
      }
    }
    if (w.alignment > 0) {
      // cos of the angle between robot->box and box->goal.
      const Eigen::ArrayXf gx = (task_.goal_xy_m.x() - box_x).transpose();
      const Eigen::ArrayXf gy = (task_.goal_xy_m.y() - box_y).transpose();
      const Eigen::ArrayXf cos_a = (dx * gx + dy * gy) / ((dx.square() + dy.square()).sqrt() * to_goal + 1e-6f);
      particle_costs_.array() += w.alignment * (1.0f - cos_a) * (to_goal / task_.alignment_fade_m).min(1.0f);
    }
    if (t + 1 == controls.size()) particle_costs_.array() += w.terminal_goal * to_goal;
    disagreement += spread_;
  }
  // A sample's cost is the mean over its particles, plus the disagreement of its rollout.
  costs->setZero(samples);
  for (int k = 0; k < per_sample; ++k) *costs += particle_costs_.segment(k * samples, samples);
  *costs /= static_cast<float>(per_sample);
  *costs += w.disagreement * disagreement;
}

void PushRolloutEvaluator::rollout_mean(const Eigen::Matrix2Xf& plan, pnn::StateBatch* states) {
  const int h = static_cast<int>(plan.cols());
  states->resize(pnn::kStateDim, h + 1);
  states->col(0) = state_;
  pnn::StateBatch current = state_;
  pnn::ControlBatch u(2, 1);
  for (int t = 0; t < h; ++t) {
    u = plan.col(t);
    mean_propagator_.step(current, u, 1, &next_objects_, &spread_);
    pnn::step_unicycle(u, task_.dt_s, &current);
    current.bottomRows(pnn::kObjectDim) = next_objects_;
    states->col(t + 1) = current;
  }
}

}  // namespace pushflow::mppi
