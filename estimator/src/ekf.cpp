#include "gimbal/estimator/ekf.hpp"

#include <cmath>

#include "ekf_update_parts.hpp"
#include "gimbal/estimator/discretization.hpp"

namespace gimbal::est {

namespace {

bool all_finite_positive(const Vec3& v) { return v.allFinite() && (v.array() > 0.0).all(); }
bool all_finite_nonneg(const Vec3& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

/// Every variance finite and positive (the cheap part of covariance_healthy()).
bool variances_valid(const Mat6& p) { return p.allFinite() && (p.diagonal().array() > 0.0).all(); }

}  // namespace

EkfStatus AttitudeBiasEkf::configure(const EkfConfig& config) {
  configured_ = false;
  initialized_ = false;
  const bool tau_ok =
      ((config.bias_state_tau_s.array() > 0.0).all()) && !config.bias_state_tau_s.hasNaN();
  if (!(std::isfinite(config.rate_hz) && config.rate_hz > 0.0) ||
      !std::isfinite(config.latitude_rad) || !all_finite_nonneg(config.arw_rad_sqrt_s) ||
      !all_finite_nonneg(config.bias_instability_rad_s) ||
      !all_finite_positive(config.bias_instability_tau_s) || !tau_ok ||
      !all_finite_positive(config.bias_prior_rad_s) ||
      !all_finite_positive(config.attitude_prior_rad) ||
      !all_finite_nonneg(config.ins_euler_sigma_rad) ||
      !all_finite_nonneg(config.encoder_sigma_rad) || !std::isfinite(config.innovation_gate_nis) ||
      config.innovation_gate_nis < 0.0 ||
      !all_finite_nonneg(config.warm_start.repeatability_rad_s) ||
      !all_finite_nonneg(config.warm_start.temperature_rad_s_per_k) ||
      !(std::isfinite(config.warm_start.max_age_s) && config.warm_start.max_age_s > 0.0) ||
      !all_finite_positive(config.ins_error_tau_s) ||
      !all_finite_nonneg(config.ins_euler_white_sigma_rad) ||
      (config.ins_error_model != InsErrorModel::kWhite &&
       config.ins_error_model != InsErrorModel::kGaussMarkov)) {
    return EkfStatus::kBadConfig;
  }
  if (config.ins_error_model == InsErrorModel::kGaussMarkov) {
    // A state with no variance, or R singular, or a driving noise that is not finite: P would
    // not stay definite. Squares, since a tiny sigma's square underflows to 0.
    const Vec3 q_e =
        2.0 * config.ins_euler_sigma_rad.cwiseAbs2().cwiseQuotient(config.ins_error_tau_s);
    if (!all_finite_positive(config.ins_euler_sigma_rad.cwiseAbs2()) ||
        !all_finite_positive(config.ins_euler_white_sigma_rad.cwiseAbs2()) ||
        !all_finite_positive(q_e)) {
      return EkfStatus::kBadConfig;
    }
  }
  config_ = config;
  w_ie_n_rad_s_ = config.earth_rate_enabled ? earth_rate_n(config.latitude_rad) : Vec3::Zero();
  q_n_ = config.arw_rad_sqrt_s.cwiseAbs2();
  q_b_ =
      2.0 * config.bias_instability_rad_s.cwiseAbs2().cwiseQuotient(config.bias_instability_tau_s);
  q_e_ = 2.0 * config.ins_euler_sigma_rad.cwiseAbs2().cwiseQuotient(config.ins_error_tau_s);
  configured_ = true;
  return EkfStatus::kOk;
}

EkfStatus AttitudeBiasEkf::retune(const EkfConfig& config) {
  const AttitudeBiasEkf before = *this;
  const EkfStatus status = configure(config);
  if (status != EkfStatus::kOk) {
    *this = before;
    return status;
  }
  c_n_m_ = before.c_n_m_;
  b_rad_s_ = before.b_rad_s_;
  p_ = before.p_;
  if (config.ins_error_model == before.config_.ins_error_model) {
    e_rad_ = before.e_rad_;
    p_xe_ = before.p_xe_;
    p_ee_ = before.p_ee_;
  } else {
    // The states come or go, from their prior. Coming: the six-state filter took the INS's
    // error for attitude, so its attitude error is J de, as at the first alignment.
    reset_ins_error();
    correlate_attitude_with_ins_error(j_ins_last_);
  }
  configured_ = true;
  initialized_ = before.initialized_;
  return EkfStatus::kOk;
}

EkfStatus AttitudeBiasEkf::initialize(const AttitudeMeasurement& z, const Vec3& b0_rad_s) {
  return initialize(z, b0_rad_s, config_.bias_prior_rad_s);
}

EkfStatus AttitudeBiasEkf::initialize(const AttitudeMeasurement& z, const Vec3& b0_rad_s,
                                      const Vec3& bias_sigma_rad_s) {
  if (!configured_) {
    return EkfStatus::kBadConfig;
  }
  const Mat3 c = measured_C_n_m(z);
  if (!c.allFinite() || !b0_rad_s.allFinite() || !bias_sigma_rad_s.allFinite() ||
      !(bias_sigma_rad_s.minCoeff() > 0.0)) {
    return EkfStatus::kBadInput;
  }
  c_n_m_ = c;
  b_rad_s_ = b0_rad_s;
  p_.setZero();
  p_.topLeftCorner<3, 3>() = config_.attitude_prior_rad.cwiseAbs2().asDiagonal();
  p_.bottomRightCorner<3, 3>() = bias_sigma_rad_s.cwiseAbs2().asDiagonal();
  prior_mean_rad_s_ = b0_rad_s;
  prior_moved_var_rad2_s2_.setZero();
  reset_ins_error();
  // The first measurement's attitude carries the INS's error: dpsi = J_ins de + (encoders).
  j_ins_last_ = ins_euler_jacobian_n(z);
  correlate_attitude_with_ins_error(j_ins_last_);
  initialized_ = true;
  return EkfStatus::kOk;
}

Mat3 AttitudeBiasEkf::coupling(double theta_m_rad) const {
  Mat3 t = Mat3::Identity();
  if (config_.model_roll_coupling) {
    t(0, 2) = -std::tan(theta_m_rad);
  }
  return t;
}

Vec3 AttitudeBiasEkf::corrected_rate(const Vec3& raw_w_m_0_m_rad_s, double theta_m_rad) const {
  return raw_w_m_0_m_rad_s - coupling(theta_m_rad) * b_rad_s_;
}

EkfStatus AttitudeBiasEkf::propagate(const RateIncrement& inc) {
  if (!initialized_) {
    return EkfStatus::kNotInitialized;
  }
  if (!inc.dtheta_m_rad.allFinite() || !std::isfinite(inc.dt_s) || inc.dt_s <= 0.0 ||
      !std::isfinite(inc.theta_m_rad) || !inc.extra_rate_psd_rad2_s.allFinite() ||
      (inc.extra_rate_psd_rad2_s.array() < 0.0).any()) {
    return EkfStatus::kBadInput;
  }
  if (std::abs(std::cos(inc.theta_m_rad)) < kMinCosElevation) {
    return EkfStatus::kSingularGeometry;  // eq. (4) and T: tan(theta_m) at +-90 deg
  }
  const double dt = inc.dt_s;
  const Mat3 t = coupling(inc.theta_m_rad);

  // Per-axis Gauss-Markov factors of the bias state.
  Vec3 phi;
  Vec3 g;
  Vec3 i_g2;
  Vec3 i_ge;
  Vec3 i_e2;
  for (int i = 0; i < 3; ++i) {
    const GaussMarkovStep s = gauss_markov_step(dt, config_.bias_state_tau_s(i));
    phi(i) = s.phi;
    g(i) = s.g;
    i_g2(i) = s.i_g2;
    i_ge(i) = s.i_ge;
    i_e2(i) = s.i_e2;
  }

  // Nominal attitude (12)-(13): rotation vector of m w.r.t. n over the step, from the
  // bias-corrected increment minus the earth rate seen in m. The bias integrates as
  // int b(s) ds = g b_hat under its own model.
  const Vec3 b_int = g.cwiseProduct(b_rad_s_);
  const Vec3 dtheta_m_n = inc.dtheta_m_rad - t * b_int - c_n_m_.transpose() * w_ie_n_rad_s_ * dt;
  const Mat3 c_mid = c_n_m_ * exp_so3(0.5 * dtheta_m_n);
  const Mat3 c_next = orthonormalize(c_n_m_ * exp_so3(dtheta_m_n));

  // Covariance: Phi = [I A; 0 D], A = C T diag(g), D = diag(phi); Q from discretization.hpp.
  const Mat3 ct = c_mid * t;
  const Mat3 a = ct * g.asDiagonal();
  const Mat3 p_pp = p_.topLeftCorner<3, 3>();
  const Mat3 p_pb = p_.topRightCorner<3, 3>();
  const Mat3 p_bb = p_.bottomRightCorner<3, 3>();
  const Mat3 a_pbb = a * p_bb;
  const Mat3 q_pp =
      ct * (dt * (q_n_ + inc.extra_rate_psd_rad2_s) + q_b_.cwiseProduct(i_g2)).asDiagonal() *
      ct.transpose();
  const Mat3 q_pb = ct * q_b_.cwiseProduct(i_ge).asDiagonal();
  const Mat3 q_bb = q_b_.cwiseProduct(i_e2).asDiagonal();
  const Mat3 pb_a = p_pb * a.transpose();
  Mat6 p_next;
  p_next.topLeftCorner<3, 3>() = p_pp + pb_a + pb_a.transpose() + a_pbb * a.transpose() + q_pp;
  const Mat3 new_pb = (p_pb + a_pbb) * phi.asDiagonal() + q_pb;
  p_next.topRightCorner<3, 3>() = new_pb;
  p_next.bottomLeftCorner<3, 3>() = new_pb.transpose();
  p_next.bottomRightCorner<3, 3>() = phi.asDiagonal() * p_bb * phi.asDiagonal() + q_bb;
  detail::symmetrize(p_next);
  if (!c_next.allFinite() || !variances_valid(p_next)) {
    return EkfStatus::kBadInput;  // finite inputs, a result that is not: nothing changed
  }
  if (ins_error_states()) {
    const InsErrorStep ie = ins_error_step(dt, a, phi);
    if (!ie.e_rad.allFinite() || !ie.p_xe.allFinite() || !ie.p_ee.allFinite() ||
        !(ie.p_ee.diagonal().array() > 0.0).all()) {
      return EkfStatus::kBadInput;
    }
    e_rad_ = ie.e_rad;
    p_xe_ = ie.p_xe;
    p_ee_ = ie.p_ee;
  }
  c_n_m_ = c_next;
  b_rad_s_ = phi.cwiseProduct(b_rad_s_);
  prior_mean_rad_s_ = phi.cwiseProduct(prior_mean_rad_s_);
  prior_moved_var_rad2_s2_ = phi.cwiseAbs2().cwiseProduct(prior_moved_var_rad2_s2_);
  p_ = p_next;
  return EkfStatus::kOk;
}

UpdateResult AttitudeBiasEkf::update(const AttitudeMeasurement& z) { return update_impl(z, true); }

UpdateResult AttitudeBiasEkf::update_attitude_only(const AttitudeMeasurement& z) {
  return update_impl(z, false);
}

UpdateResult AttitudeBiasEkf::update_impl(const AttitudeMeasurement& z, bool estimate_bias) {
  UpdateResult r;
  if (!initialized_) {
    return r;
  }
  if (ins_error_states()) {
    return update_with_ins_error(z, estimate_bias);
  }
  const Mat3 c_mea = measured_C_n_m(z);
  if (!c_mea.allFinite()) {
    return r;
  }
  // Eqs. (25)-(26): M = C_hat C_mea^T = exp([dpsi - dpsi_mea] x) to first order.
  r.innovation_rad = log_so3(c_n_m_ * c_mea.transpose());
  j_ins_last_ = ins_euler_jacobian_n(z);
  const Mat3 r_n =
      measurement_covariance_n(z, config_.ins_euler_sigma_rad, config_.encoder_sigma_rad);
  const Mat3 s = p_.topLeftCorner<3, 3>() + r_n;
  r.innovation_cov_rad2 = s;
  const Eigen::LLT<Mat3> llt(s);
  if (!detail::gate_innovation(llt, config_.innovation_gate_nis, r)) {
    return r;
  }

  // K = P H^T S^-1 with H = [I 0].
  const Eigen::Matrix<double, 6, 3> ph = p_.leftCols<3>();
  Eigen::Matrix<double, 6, 3> k = detail::kalman_gain<6>(llt, ph);
  if (!estimate_bias) {
    // Schmidt update: the bias rows of the gain are zero, so db = 0 and, with the Joseph form
    // below, P_bb stays as it was while P_pp and P_pb follow the suboptimal gain.
    k.bottomRows<3>().setZero();
  }
  const Vec6 dx = k * r.innovation_rad;

  // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T.
  Mat6 i_kh = Mat6::Identity();
  i_kh.leftCols<3>() -= k;
  Mat6 p = i_kh * p_ * i_kh.transpose() + k * r_n * k.transpose();

  // Error-state reset: C_hat <- exp(-[dpsi x]) C_hat, b_hat <- b_hat + db, and the covariance
  // through the reset Jacobian G = diag(I - [dpsi/2 x], I).
  const Vec3 dpsi = dx.head<3>();
  const Mat3 c_next = orthonormalize(exp_so3(-dpsi) * c_n_m_);
  detail::reset_attitude_covariance<6>(p, dpsi);
  if (!dx.allFinite() || !c_next.allFinite() || !variances_valid(p)) {
    return r;  // not accepted: a result that is not finite, or a variance not positive
  }
  c_n_m_ = c_next;
  b_rad_s_ += dx.tail<3>();
  // The bias moved by K_b nu, whose covariance under the model is K_b S K_b^T.
  const Eigen::Matrix<double, 3, 3> k_b = k.bottomRows<3>();
  prior_moved_var_rad2_s2_ += (k_b * s * k_b.transpose()).diagonal();
  p_ = p;
  r.accepted = true;
  return r;
}

void AttitudeBiasEkf::reset_bias() {
  b_rad_s_.setZero();
  prior_mean_rad_s_.setZero();
  prior_moved_var_rad2_s2_.setZero();
  p_.topRightCorner<3, 3>().setZero();
  p_.bottomLeftCorner<3, 3>().setZero();
  p_.bottomRightCorner<3, 3>() = config_.bias_prior_rad_s.cwiseAbs2().asDiagonal();
  p_xe_.bottomRows<3>().setZero();
}

void AttitudeBiasEkf::restart_bias_cold() {
  // The attitude kept, its covariance back to the prior: it has been corrected with the
  // wrong bias since the start, and its error is correlated with the bias error in a way the
  // filter's covariance does not know.
  b_rad_s_.setZero();
  p_.setZero();
  p_.topLeftCorner<3, 3>() = config_.attitude_prior_rad.cwiseAbs2().asDiagonal();
  p_.bottomRightCorner<3, 3>() = config_.bias_prior_rad_s.cwiseAbs2().asDiagonal();
  prior_mean_rad_s_.setZero();
  prior_moved_var_rad2_s2_.setZero();
  if (ins_error_states()) {
    // The INS errors kept: the bias's and theirs no longer correlated, the attitude's prior on
    // top of the part of its error they explain (so the 9x9 stays definite: its Schur
    // complement is the prior).
    p_xe_.bottomRows<3>().setZero();
    const Mat3 p_pe = p_xe_.topRows<3>();
    const Eigen::LLT<Mat3> llt(p_ee_);
    Mat3 explained;
    for (int i = 0; i < 3; ++i) {  // P_pe P_ee^-1 P_ep, one vector solve per column
      explained.col(i) = p_pe * llt.solve(p_pe.row(i).transpose());
    }
    p_.topLeftCorner<3, 3>() += 0.5 * (explained + explained.transpose());
  }
}

Vec3 AttitudeBiasEkf::bias_prior_consistency() const {
  Vec3 z = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    if (prior_moved_var_rad2_s2_(i) > 0.0) {
      z(i) = (b_rad_s_(i) - prior_mean_rad_s_(i)) / std::sqrt(prior_moved_var_rad2_s2_(i));
    }
  }
  return z;
}

bool AttitudeBiasEkf::covariance_healthy() const {
  if (!p_.allFinite() || !p_.isApprox(p_.transpose(), 1e-9)) {
    return false;
  }
  if (ins_error_states()) {
    const Mat9 p = full_covariance();
    if (!p.allFinite() || !p.isApprox(p.transpose(), 1e-9)) {
      return false;
    }
    const Eigen::LLT<Mat9> llt(p);
    return llt.info() == Eigen::Success;
  }
  const Eigen::LLT<Mat6> llt(p_);
  return llt.info() == Eigen::Success;
}

}  // namespace gimbal::est
