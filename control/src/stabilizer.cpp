// PI stabilization with dynamic inversion, eqs. (29)-(32); see stabilizer.hpp for the
// discretization, the trim feedforward and the anti-windup rule.
#include "gimbal/control/stabilizer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gimbal/control/pole_matching.hpp"

namespace gimbal::ctl {
namespace {

[[nodiscard]] bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

[[nodiscard]] bool inputs_finite(const StabilizerInput& in) {
  return std::isfinite(in.q_m_rad_s) && std::isfinite(in.r_m_rad_s) &&
         std::isfinite(in.q_md_rad_s) && std::isfinite(in.r_md_rad_s) &&
         std::isfinite(in.psi_m_rad) && std::isfinite(in.theta_m_rad) &&
         std::isfinite(in.psi_m_rate_rad_s) && std::isfinite(in.theta_m_rate_rad_s);
}

}  // namespace

Eigen::Vector2d joint_rate_error(const StabilizerInput& in, double max_elevation_rad) {
  const double theta_rad = std::clamp(in.theta_m_rad, -max_elevation_rad, max_elevation_rad);
  return {(in.r_md_rad_s - in.r_m_rad_s) / std::cos(theta_rad), in.q_md_rad_s - in.q_m_rad_s};
}

StabilizerStatus Stabilizer::configure(const StabilizerConfig& config, const LinearModel& model) {
  configured_ = false;
  kp_.setZero();
  ki_.setZero();
  kp_d_.setZero();
  ki_d_.setZero();
  dt_s_ = 0.0;
  a_prime_.setZero();
  b_prime_inv_.setZero();
  tau_trim_N_m_.setZero();
  tau_max_N_m_.setZero();
  reset();

  if (!positive_finite(config.rate_hz)) {
    return StabilizerStatus::kBadRate;
  }
  const double dt_s = 1.0 / config.rate_hz;
  Eigen::Vector2d wn_rad_s;
  for (Eigen::Index i = 0; i < 2; ++i) {
    const double wn_hz = axis_wn_hz(config, static_cast<std::size_t>(i));
    wn_rad_s(i) = 2.0 * std::numbers::pi * wn_hz;
    if (!positive_finite(config.wn_hz) || !positive_finite(wn_hz) || !positive_finite(config.xi) ||
        !(wn_rad_s(i) * dt_s < 1.0)) {
      return StabilizerStatus::kBadGains;
    }
  }
  if (!positive_finite(config.tau_max_a_N_m) || !positive_finite(config.tau_max_e_N_m) ||
      !positive_finite(config.max_elevation_rad) ||
      !(config.max_elevation_rad < 0.5 * std::numbers::pi)) {
    return StabilizerStatus::kBadLimits;
  }
  const Eigen::Matrix<double, 2, 4> a_prime = model.C_l * model.A_l;
  const Eigen::Matrix2d b_prime = model.C_l * model.B_l;
  const double det = b_prime.determinant();
  // Relative test: |det| against the product of the row norms (Hadamard bound).
  const double scale = b_prime.row(0).norm() * b_prime.row(1).norm();
  if (!a_prime.allFinite() || !b_prime.allFinite() || !model.tau_trim_N_m.allFinite() ||
      !(std::abs(det) > 1e-9 * scale)) {
    return StabilizerStatus::kSingularModel;
  }

  std::array<NotchCascade, 2> notches{};
  if (notches[0].configure(config.notch_a, config.notch_count_a, config.rate_hz) !=
          NotchStatus::kOk ||
      notches[1].configure(config.notch_e, config.notch_count_e, config.rate_hz) !=
          NotchStatus::kOk) {
    return StabilizerStatus::kBadNotch;
  }

  config_ = config;
  notches_ = notches;
  dt_s_ = dt_s;
  for (Eigen::Index i = 0; i < 2; ++i) {
    kp_(i) = 2.0 * config.xi * wn_rad_s(i);
    ki_(i) = wn_rad_s(i) * wn_rad_s(i);
    const DiscretePiGains gains = pole_matched_pi_gains(wn_rad_s(i), config.xi, dt_s);
    kp_d_(i) = gains.kp_1_s;
    ki_d_(i) = gains.ki_1_s2;
  }
  a_prime_ = a_prime;
  b_prime_inv_ = b_prime.inverse();
  tau_trim_N_m_ = model.tau_trim_N_m;
  tau_max_N_m_ = Eigen::Vector2d(config.tau_max_a_N_m, config.tau_max_e_N_m);
  configured_ = true;
  return StabilizerStatus::kOk;
}

StabilizerStatus Stabilizer::retune(const StabilizerConfig& config, const LinearModel& model) {
  const Stabilizer before = *this;
  const StabilizerStatus status = configure(config, model);
  if (status != StabilizerStatus::kOk) {
    *this = before;
    return status;
  }
  StabilizerConfig same_gains = config;
  same_gains.wn_hz = before.config_.wn_hz;
  same_gains.wn_a_hz = before.config_.wn_a_hz;
  same_gains.wn_e_hz = before.config_.wn_e_hz;
  same_gains.xi = before.config_.xi;
  same_gains.tau_max_a_N_m = before.config_.tau_max_a_N_m;
  same_gains.tau_max_e_N_m = before.config_.tau_max_e_N_m;
  const bool same_model = before.a_prime_ == a_prime_ && before.b_prime_inv_ == b_prime_inv_ &&
                          before.tau_trim_N_m_ == tau_trim_N_m_;
  if (before.configured_ && same_gains == before.config_ && same_model) {
    integral_ = before.integral_.cwiseProduct(before.ki_d_).cwiseQuotient(ki_d_);
    notches_ = before.notches_;
  }
  return StabilizerStatus::kOk;
}

void Stabilizer::reset() {
  integral_.setZero();
  for (NotchCascade& n : notches_) {
    n.reset();
  }
}

Eigen::Vector2d Stabilizer::torque(const Eigen::Vector2d& e, const Eigen::Vector2d& integral,
                                   const Eigen::Vector4d& x) const {
  const Eigen::Vector2d ydd_c_rad_s2 =
      kp_d_.cwiseProduct(e) + ki_d_.cwiseProduct(integral);             // (31), per axis
  return b_prime_inv_ * (ydd_c_rad_s2 - a_prime_ * x) + tau_trim_N_m_;  // (30) + trim
}

StabilizerOutput Stabilizer::step(const StabilizerInput& in) {
  StabilizerOutput out;
  if (!configured_) {
    out.status = StabilizerStatus::kNotConfigured;
    return out;
  }
  if (!inputs_finite(in)) {
    out.status = StabilizerStatus::kBadInput;
    return out;
  }
  const Eigen::Vector2d e = joint_rate_error(in, config_.max_elevation_rad);  // (32)
  const Eigen::Vector4d x(in.psi_m_rad, in.theta_m_rad, in.psi_m_rate_rad_s, in.theta_m_rate_rad_s);

  // Conditional integration, decided on the command built with the previous integral: an
  // axis whose command is already clamped with its error pushing further in is not integrated.
  const Eigen::Vector2d tau_before = torque(e, integral_, x);
  Eigen::Vector2d d_integral = dt_s_ * e;
  for (Eigen::Index i = 0; i < 2; ++i) {
    const bool pushing_up = tau_before(i) > tau_max_N_m_(i) && e(i) > 0.0;
    const bool pushing_down = tau_before(i) < -tau_max_N_m_(i) && e(i) < 0.0;
    const bool hold = config_.anti_windup && (pushing_up || pushing_down);
    if (hold) {
      d_integral(i) = 0.0;
    }
    (i == 0 ? out.integral_held_a : out.integral_held_e) = hold;
  }
  integral_ += d_integral;
  // Same as torque(e, integral_, x): the command is linear in the integral.
  Eigen::Vector2d tau = tau_before + b_prime_inv_ * ki_d_.cwiseProduct(d_integral);
  for (Eigen::Index i = 0; i < 2; ++i) {
    tau(i) = notches_[static_cast<std::size_t>(i)].step(tau(i));
  }

  out.saturated_a = std::abs(tau(0)) > tau_max_N_m_(0);
  out.saturated_e = std::abs(tau(1)) > tau_max_N_m_(1);
  out.tau_a_N_m = std::clamp(tau(0), -tau_max_N_m_(0), tau_max_N_m_(0));
  out.tau_e_N_m = std::clamp(tau(1), -tau_max_N_m_(1), tau_max_N_m_(1));
  out.status = StabilizerStatus::kOk;
  return out;
}

}  // namespace gimbal::ctl
