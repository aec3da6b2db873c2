// The parts of the measurement update that the six-state filter (ekf.cpp) and the nine-state
// one (ekf_ins_error.cpp) share: the gate, the gain and the covariance step of the error-state
// reset, on N states whose first three are the attitude error. Internal to the estimator.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "gimbal/estimator/ekf.hpp"

namespace gimbal::est::detail {

template <int N>
void symmetrize(Eigen::Matrix<double, N, N>& p) {
  p = 0.5 * (p + p.transpose()).eval();
}

/// S = L L^T factored, NIS = nu' S^-1 nu into r.nis; false when S is not positive definite or
/// the NIS is not finite or above the gate (gate_nis > 0).
inline bool gate_innovation(const Eigen::LLT<Mat3>& llt, double gate_nis, UpdateResult& r) {
  if (llt.info() != Eigen::Success) {
    return false;
  }
  r.nis = r.innovation_rad.dot(llt.solve(r.innovation_rad));
  return std::isfinite(r.nis) && !(gate_nis > 0.0 && r.nis > gate_nis);
}

/// K = P H^T S^-1. One row of K per solve: Eigen's matrix right-hand-side solve keeps a heap
/// fallback (for dynamic sizes) that would link malloc into the board build; the vector solve
/// has none.
template <int N>
Eigen::Matrix<double, N, 3> kalman_gain(const Eigen::LLT<Mat3>& llt,
                                        const Eigen::Matrix<double, N, 3>& ph) {
  Eigen::Matrix<double, N, 3> k;
  for (int i = 0; i < N; ++i) {
    k.row(i) = llt.solve(ph.row(i).transpose()).transpose();
  }
  return k;
}

/// The covariance step of the error-state reset C_hat <- exp(-[dpsi x]) C_hat: the attitude
/// rows and columns through G = I - [dpsi/2 x], the rest unchanged; then symmetrised.
template <int N>
void reset_attitude_covariance(Eigen::Matrix<double, N, N>& p, const Vec3& dpsi) {
  const Mat3 g = Mat3::Identity() - 0.5 * skew(dpsi);
  p.template topLeftCorner<3, 3>() = g * p.template topLeftCorner<3, 3>() * g.transpose();
  p.template topRightCorner<3, N - 3>() = g * p.template topRightCorner<3, N - 3>();
  p.template bottomLeftCorner<N - 3, 3>() = p.template topRightCorner<3, N - 3>().transpose();
  symmetrize(p);
}

}  // namespace gimbal::est::detail
