#include "pnp_solver/pose_refiner.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushflow::pnp_solver {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Evaluation {
  double cost = 0.0;  // sum of squared pixel residuals
  Matrix6d jtj;
  Vector6d jtr;
};

// Points per block. Each block fills the columns of A = [J | r] (two rows per point, u rows then v rows) in one
// vectorizable pass; A^T A, whose blocks are J^T J, J^T r and r^T r, is then summed column pair by column pair
// with kLanes partial sums, a form the compiler vectorizes without reassociating floating-point sums.
constexpr int kBlock = 128;
constexpr int kLanes = 8;
constexpr int kRows = 2 * kBlock;  // a multiple of kLanes

// Cost and normal equations at (R, t). A point at or behind the camera makes the cost infinite.
Evaluation evaluate(const PinholeCamera& cam, const double* u, const double* v, const double* x, const double* y,
                    const double* z, int n, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  alignas(64) double col[7][kRows];
  double sums[7][7][kLanes] = {};
  const double fx = cam.fx, fy = cam.fy, cx = cam.cx, cy = cam.cy;
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2), t0 = t(0), t1 = t(1), t2 = t(2);
  bool behind = false;
  for (int begin = 0; begin < n; begin += kBlock) {
    const int b = std::min(kBlock, n - begin);
    const double *xs = x + begin, *ys = y + begin, *zs = z + begin, *us = u + begin, *vs = v + begin;
    for (int i = 0; i < b; ++i) {
      const double X = r00 * xs[i] + r01 * ys[i] + r02 * zs[i] + t0;
      const double Y = r10 * xs[i] + r11 * ys[i] + r12 * zs[i] + t1;
      const double Z = r20 * xs[i] + r21 * ys[i] + r22 * zs[i] + t2;
      behind |= !(Z > 1e-9);
      const double iz = 1.0 / Z;
      const double xn = X * iz, yn = Y * iz;
      // d(residual)/d(w, v) for the left increment; see the header.
      col[0][i] = -fx * xn * yn;
      col[1][i] = fx * (1.0 + xn * xn);
      col[2][i] = -fx * yn;
      col[3][i] = fx * iz;
      col[4][i] = 0.0;
      col[5][i] = -fx * iz * xn;
      col[6][i] = fx * xn + cx - us[i];
      col[0][kBlock + i] = -fy * (1.0 + yn * yn);
      col[1][kBlock + i] = fy * xn * yn;
      col[2][kBlock + i] = fy * xn;
      col[3][kBlock + i] = 0.0;
      col[4][kBlock + i] = fy * iz;
      col[5][kBlock + i] = -fy * iz * yn;
      col[6][kBlock + i] = fy * yn + cy - vs[i];
    }
    if (b < kBlock) {  // zero rows add nothing
      for (int c = 0; c < 7; ++c) {
        std::fill(col[c] + b, col[c] + kBlock, 0.0);
        std::fill(col[c] + kBlock + b, col[c] + kRows, 0.0);
      }
    }
    for (int c1 = 0; c1 < 7; ++c1) {
      for (int c2 = c1; c2 < 7; ++c2) {
        double* acc = sums[c1][c2];
        for (int i = 0; i < kRows; i += kLanes) {
          for (int k = 0; k < kLanes; ++k) acc[k] += col[c1][i + k] * col[c2][i + k];
        }
      }
    }
  }
  Evaluation e;
  if (behind) {
    e.cost = std::numeric_limits<double>::infinity();
    return e;
  }
  Eigen::Matrix<double, 7, 7> ata;
  for (int c1 = 0; c1 < 7; ++c1) {
    for (int c2 = c1; c2 < 7; ++c2) {
      double total = 0.0;
      for (int k = 0; k < kLanes; ++k) total += sums[c1][c2][k];
      ata(c1, c2) = ata(c2, c1) = total;
    }
  }
  e.jtj = ata.topLeftCorner<6, 6>();
  e.jtr = ata.block<6, 1>(0, 6);
  e.cost = ata(6, 6);
  return e;
}

}  // namespace

RefineStats refine_pose_lm(const PinholeCamera& camera, const double* u, const double* v, const double* x,
                           const double* y, const double* z, int n, int max_iterations, Eigen::Matrix3d* R_C_O,
                           Eigen::Vector3d* t_C_O) {
  RefineStats stats;
  if (n <= 0) return stats;
  Eigen::Matrix3d R = *R_C_O;
  Eigen::Vector3d t = *t_C_O;
  Evaluation current = evaluate(camera, u, v, x, y, z, n, R, t);
  if (!std::isfinite(current.cost)) {
    stats.rms_px = std::numeric_limits<double>::infinity();
    return stats;
  }
  double damping = 1e-4;  // relative to the diagonal; starts close to Gauss-Newton
  for (int it = 0; it < max_iterations; ++it) {
    ++stats.iterations;
    Matrix6d a = current.jtj;
    a.diagonal() *= (1.0 + damping);
    const Vector6d delta = a.ldlt().solve(-current.jtr);
    if (!delta.allFinite()) break;
    // Radians and metres: a step of 1e-8 moves no pixel measurably (1e-8 rad at fx = 1000 px is 1e-5 px).
    if (delta.norm() < 1e-8) {
      stats.converged = true;
      break;
    }
    const Eigen::Vector3d w = delta.head<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d dR =
        angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d R_new = dR * R;
    const Eigen::Vector3d t_new = dR * t + delta.tail<3>();
    Evaluation candidate = evaluate(camera, u, v, x, y, z, n, R_new, t_new);
    if (candidate.cost < current.cost) {
      const double decrease = current.cost - candidate.cost;
      R = R_new;
      t = t_new;
      current = candidate;
      damping = std::max(damping * 0.1, 1e-9);
      // A relative decrease of 1e-7 changes the pose far below its noise-level uncertainty.
      if (decrease <= 1e-7 * current.cost) {
        stats.converged = true;
        break;
      }
    } else {
      damping *= 10.0;
      if (damping > 1e4) {
        stats.converged = true;  // no step decreases the cost: a minimum up to numerical precision
        break;
      }
    }
  }
  *R_C_O = R;
  *t_C_O = t;
  stats.rms_px = std::sqrt(current.cost / n);
  return stats;
}

}  // namespace pushflow::pnp_solver
