// The INS Euler-error states of AttitudeBiasEkf (ins_error_model = kGaussMarkov;
// docs/estimator.md, "A correlated INS"). The error state is [dpsi, db, de], 9 long:
//
//   de' = -de / tau_e + w_e          (per angle, w_e of PSD 2 sigma_e^2 / tau_e)
//   Phi = [I A 0; 0 D 0; 0 0 E],  E = diag(e^(-dt/tau_e)),  Q_ee = diag(q_e int_0^dt e^(-2s/tau))
//
// and the measurement, formed from the INS angles minus e_hat, has the error J_ins de in n:
//   z = vee(log(C_hat C_mea^T)) = dpsi - J_ins de - v,   H = [I 0 -J_ins],
// v the white part (ins_euler_white_sigma_rad and the encoders).
#include <cmath>

#include "ekf_update_parts.hpp"
#include "gimbal/estimator/discretization.hpp"
#include "gimbal/estimator/ekf.hpp"

namespace gimbal::est {

namespace {

using Mat93 = Eigen::Matrix<double, 9, 3>;

}  // namespace

Mat9 AttitudeBiasEkf::full_covariance() const {
  Mat9 p;
  p.topLeftCorner<6, 6>() = p_;
  p.topRightCorner<6, 3>() = p_xe_;
  p.bottomLeftCorner<3, 6>() = p_xe_.transpose();
  p.bottomRightCorner<3, 3>() = p_ee_;
  return p;
}

void AttitudeBiasEkf::reset_ins_error() {
  e_rad_.setZero();
  p_xe_.setZero();
  p_ee_.setZero();
  if (ins_error_states()) {
    p_ee_ = config_.ins_euler_sigma_rad.cwiseAbs2().asDiagonal();  // the stationary variance
  }
}

void AttitudeBiasEkf::correlate_attitude_with_ins_error(const Mat3& j_ins) {
  if (ins_error_states()) {
    p_.topLeftCorner<3, 3>() += j_ins * p_ee_ * j_ins.transpose();
    p_xe_.topRows<3>() = j_ins * p_ee_;
  }
}

AttitudeBiasEkf::InsErrorStep AttitudeBiasEkf::ins_error_step(double dt_s, const Mat3& a,
                                                              const Vec3& d) const {
  Vec3 e_phi;
  Vec3 e_i_e2;
  for (int i = 0; i < 3; ++i) {
    const GaussMarkovStep s = gauss_markov_step(dt_s, config_.ins_error_tau_s(i));
    e_phi(i) = s.phi;
    e_i_e2(i) = s.i_e2;
  }
  InsErrorStep out;
  out.e_rad = e_phi.cwiseProduct(e_rad_);
  // [dpsi; db] rows: [I A; 0 D] P_xe E.
  const Mat3 p_pe = p_xe_.topRows<3>();
  const Mat3 p_be = p_xe_.bottomRows<3>();
  out.p_xe.topRows<3>() = (p_pe + a * p_be) * e_phi.asDiagonal();
  out.p_xe.bottomRows<3>() = d.asDiagonal() * p_be * e_phi.asDiagonal();
  out.p_ee = e_phi.asDiagonal() * p_ee_ * e_phi.asDiagonal();
  out.p_ee += q_e_.cwiseProduct(e_i_e2).asDiagonal();
  out.p_ee = 0.5 * (out.p_ee + out.p_ee.transpose()).eval();
  return out;
}

UpdateResult AttitudeBiasEkf::update_with_ins_error(const AttitudeMeasurement& z,
                                                    bool estimate_bias) {
  UpdateResult r;
  AttitudeMeasurement corrected = z;
  corrected.roll_rad -= e_rad_.x();
  corrected.pitch_rad -= e_rad_.y();
  corrected.yaw_rad -= e_rad_.z();
  const Mat3 c_mea = measured_C_n_m(corrected);
  if (!c_mea.allFinite()) {
    return r;
  }
  r.innovation_rad = log_so3(c_n_m_ * c_mea.transpose());
  const Mat3 j = ins_euler_jacobian_n(corrected);
  j_ins_last_ = j;
  const Mat3 r_n = measurement_covariance_n(corrected, config_.ins_euler_white_sigma_rad,
                                            config_.encoder_sigma_rad);
  const Mat9 p9 = full_covariance();
  // P H^T with H = [I 0 -J].
  const Mat93 ph = p9.leftCols<3>() - p9.rightCols<3>() * j.transpose();
  const Mat3 s = ph.topRows<3>() - j * ph.bottomRows<3>() + r_n;
  const Mat3 s_sym = 0.5 * (s + s.transpose());
  r.innovation_cov_rad2 = s_sym;
  const Eigen::LLT<Mat3> llt(s_sym);
  if (!detail::gate_innovation(llt, config_.innovation_gate_nis, r)) {
    return r;
  }
  Mat93 k = detail::kalman_gain<9>(llt, ph);
  if (!estimate_bias) {
    // Schmidt update (update_attitude_only): only the attitude is corrected; the bias and the
    // INS errors, and their covariance, are left as they were.
    k.bottomRows<6>().setZero();
  }
  const Eigen::Matrix<double, 9, 1> dx = k * r.innovation_rad;

  // Joseph form with K H = [K 0 -K J].
  Mat9 i_kh = Mat9::Identity();
  i_kh.leftCols<3>() -= k;
  i_kh.rightCols<3>() += k * j;
  Mat9 p = i_kh * p9 * i_kh.transpose() + k * r_n * k.transpose();

  // Error-state reset, as ekf.cpp's.
  const Vec3 dpsi = dx.head<3>();
  const Mat3 c_next = orthonormalize(exp_so3(-dpsi) * c_n_m_);
  detail::reset_attitude_covariance<9>(p, dpsi);
  if (!dx.allFinite() || !c_next.allFinite() || !p.allFinite() ||
      !(p.diagonal().array() > 0.0).all()) {
    return r;
  }
  c_n_m_ = c_next;
  b_rad_s_ += dx.segment<3>(3);
  e_rad_ += dx.tail<3>();
  const Mat3 k_b = k.middleRows<3>(3);
  prior_moved_var_rad2_s2_ += (k_b * s_sym * k_b.transpose()).diagonal();
  p_ = p.topLeftCorner<6, 6>();
  p_xe_ = p.topRightCorner<6, 3>();
  p_ee_ = p.bottomRightCorner<3, 3>();
  r.accepted = true;
  return r;
}

}  // namespace gimbal::est
