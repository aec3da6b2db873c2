// The PI stabilization loop with dynamic inversion of Section 5, eqs. (29)-(32).
//
// Each step (at the inner rate) takes the bias-corrected inertial rates q_m, r_m of the sight
// (DTG minus the estimator's bias), the desired inertial rates (zero for the paper's
// stabilization), the joint angles and a joint-rate estimate, and returns the two torque
// commands:
//   e      = [(r_md - r_m) / cos(theta_m), q_md - q_m]                      (32)
//   ydd_c  = K_p e + K_i integral(e)                                        (31)
//   tau    = (B')^-1 (ydd_c - A' x) + tau_trim,  A' = C_l A_l, B' = C_l B_l  (29)-(30)
// with K_p = 2 xi wn, K_i = wn^2 on both axes (the continuous design gains, kp()/ki()).
//
// Discretization: step() runs the pole-matched discrete PI of pole_matching.hpp with gains
// kp_discrete(), ki_discrete(), so the sampled closed loop of the inverted plant has its poles
// at exp(s_i T) of the continuous design (at wn T = 0.31 naive gains would give xi = 0.94).
// The integral is the backward-Euler sum I[k] = I[k-1] + T e[k], in rad.
//
// Trim feedforward: the linear model is x' = A_l x + B_l (u - tau_trim), so tau_trim (the
// torque that holds the elevation mass imbalance against gravity at the point) is added to
// the inverted torque; the integrators then do not have to learn it at start-up.
//
// Torque limits and anti-windup: each torque is clamped to +-tau_max. Conditional
// integration, decided on the command computed with the previous integral: while that command
// of axis i is beyond its limit and e_i has the sign that pushes it further (e_i > 0 above
// +tau_max, e_i < 0 below -tau_max), I_i is held (B'^-1 = M0 has a positive diagonal, so e_i
// grows tau_i; the small M0 cross term is not used for the decision). Otherwise it integrates,
// so the integral overshoots what the limit needs by at most one step's increment, and the
// loop cannot stall just below a limit. Integration resumes as soon as the error reverses or
// the command leaves the clamp, so the loop recovers without the overshoot of a wound-up
// integrator.
//
// Notch filters: each axis's command (the inverted torque plus trim) goes through up to
// kMaxNotchesPerAxis notches (notch_filter.hpp) before the clamp, so that the clamp and the
// saturation flags see what the amplifier gets. They pass DC exactly, so the trim and the
// integrators' steady state are theirs unchanged; the anti-windup decision is made on the
// command before them (a notch changes a resonance's band, not the low-frequency saturation
// the scheme is about). None by default: the paper's loop.
//
// Timing assumption of the design: the torque computed from the sample at kT is applied from
// kT over one period (no extra sample of delay).
//
// Pure: no clock, no I/O, no heap, no exceptions. The step period is configured.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <cstdint>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/notch_filter.hpp"

namespace gimbal::ctl {

struct StabilizerConfig {
  double wn_hz = 100.0;  ///< closed-loop natural frequency (wn = 2 pi wn_hz rad/s), both axes
  /// An axis's own natural frequency, in place of wn_hz (0: wn_hz): an axis with a structural
  /// mode needs a slower loop than the other (docs/tuning.md). Through the dynamic inversion the
  /// two axes' loops are decoupled, so each has its own PI.
  double wn_a_hz = 0.0;
  double wn_e_hz = 0.0;
  double xi = 0.8;                 ///< closed-loop damping ratio
  double rate_hz = 2000.0;         ///< inner-loop rate; step() is called at this rate
  double tau_max_a_N_m = 20.0;     ///< azimuth amplifier limit
  double tau_max_e_N_m = 15.0;     ///< elevation amplifier limit
  double max_elevation_rad = 1.3;  ///< |theta_m| beyond this clamps sec(theta_m)
  /// Conditional integration while saturated. Always true in flight code; false exists only so
  /// that tests can show the windup the scheme prevents.
  bool anti_windup = true;
  /// Notches on the azimuth and elevation torque commands: the first notch_count_* entries.
  std::array<NotchConfig, kMaxNotchesPerAxis> notch_a{};
  std::array<NotchConfig, kMaxNotchesPerAxis> notch_e{};
  std::uint8_t notch_count_a = 0;
  std::uint8_t notch_count_e = 0;
  bool operator==(const StabilizerConfig&) const = default;
};

struct StabilizerInput {
  double q_m_rad_s = 0.0;         ///< bias-corrected inertial pitch rate of m, in m
  double r_m_rad_s = 0.0;         ///< bias-corrected inertial yaw rate of m, in m
  double q_md_rad_s = 0.0;        ///< desired inertial pitch rate (0: hold)
  double r_md_rad_s = 0.0;        ///< desired inertial yaw rate (0: hold)
  double psi_m_rad = 0.0;         ///< azimuth encoder
  double theta_m_rad = 0.0;       ///< elevation encoder
  double psi_m_rate_rad_s = 0.0;  ///< joint rate estimate (for the A' x term)
  double theta_m_rate_rad_s = 0.0;
};

enum class StabilizerStatus {
  kOk,
  kBadRate,        ///< rate_hz not finite or <= 0
  kBadGains,       ///< wn or xi not finite or <= 0, or wn T >= 1
  kBadLimits,      ///< a torque limit not finite or <= 0, or max_elevation outside (0, pi/2)
  kSingularModel,  ///< model not finite or B' = C_l B_l not invertible
  kNotConfigured,  ///< step() before a successful configure()
  kBadInput,       ///< step() input not finite: zero torque, integrators held
  kBadNotch,       ///< a notch refused by design_notch() at rate_hz, or too many of them
};

struct StabilizerOutput {
  double tau_a_N_m = 0.0;
  double tau_e_N_m = 0.0;
  bool saturated_a = false;
  bool saturated_e = false;
  bool integral_held_a = false;  ///< anti-windup held the azimuth integral this step
  bool integral_held_e = false;  ///< anti-windup held the elevation integral this step
  StabilizerStatus status = StabilizerStatus::kNotConfigured;  ///< torques are 0 unless kOk
};

/// The natural frequency axis 0 (azimuth) or 1 (elevation) is designed for: its own, or wn_hz.
[[nodiscard]] inline double axis_wn_hz(const StabilizerConfig& c, std::size_t axis) {
  const double own = axis == 0 ? c.wn_a_hz : c.wn_e_hz;
  return own != 0.0 ? own : c.wn_hz;
}

/// Eq. (32): joint-rate error [psi_md_dot - psi_m_dot, theta_md_dot - theta_m_dot] in rad/s
/// from the task-frame rates, with |theta_m| clamped to max_elevation_rad for the secant.
[[nodiscard]] Eigen::Vector2d joint_rate_error(const StabilizerInput& in, double max_elevation_rad);

class Stabilizer {
 public:
  /// Validates the config and the model; on failure the stabilizer outputs zero torque.
  /// Accepts rate_hz finite and > 0; wn_hz (and each axis's own, when not 0) finite and > 0
  /// with wn T < 1 rad (wn_hz <
  /// rate_hz / (2 pi): 318 Hz at 2 kHz; beyond it a fraction of a sample of unmodelled delay
  /// costs a large share of the phase margin); xi finite and > 0; torque limits finite and
  /// > 0; max_elevation_rad in (0, pi/2); a finite model with B' invertible; every notch
  /// accepted by design_notch() at rate_hz. Checked in that order; the first failure is
  /// returned. Resets the integrators and the notches in either case.
  [[nodiscard]] StabilizerStatus configure(const StabilizerConfig& config,
                                           const LinearModel& model);
  /// A change on the running loop (docs/firmware/parameters.md): when config differs from the
  /// configured one only in the gains (wn_hz, wn_a_hz, wn_e_hz, xi) and the torque limits,
  /// the integrators and the notches' state are kept and each axis's integral is rescaled by
  /// ki_old / ki_new, so that the integral's share of the command does not jump (bumpless);
  /// any other change is configure() (integrators cleared). Refused (status not kOk): the
  /// stabilizer is left as it was.
  [[nodiscard]] StabilizerStatus retune(const StabilizerConfig& config, const LinearModel& model);
  /// One inner-loop period. Not configured or non-finite input: zero torque and a status.
  [[nodiscard]] StabilizerOutput step(const StabilizerInput& in);
  void reset();  ///< clears the integrators and the notches' state

  // The gains of axis 0 (azimuth) or 1 (elevation).
  /// Continuous design gain 2 xi wn, 1/s.
  [[nodiscard]] double kp(Eigen::Index axis = 0) const { return kp_(axis); }
  /// Continuous design gain wn^2, 1/s^2.
  [[nodiscard]] double ki(Eigen::Index axis = 0) const { return ki_(axis); }
  /// Pole-matched, used by step().
  [[nodiscard]] double kp_discrete(Eigen::Index axis = 0) const { return kp_d_(axis); }
  [[nodiscard]] double ki_discrete(Eigen::Index axis = 0) const { return ki_d_(axis); }
  [[nodiscard]] Eigen::Vector2d integral() const { return integral_; }  ///< rad, [az, el]

 private:
  [[nodiscard]] Eigen::Vector2d torque(const Eigen::Vector2d& e, const Eigen::Vector2d& integral,
                                       const Eigen::Vector4d& x) const;

  StabilizerConfig config_{};
  Eigen::Matrix<double, 2, 4> a_prime_ = Eigen::Matrix<double, 2, 4>::Zero();
  Eigen::Matrix2d b_prime_inv_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d tau_trim_N_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d tau_max_N_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d integral_ = Eigen::Vector2d::Zero();
  std::array<NotchCascade, 2> notches_{};  ///< [az, el]
  Eigen::Vector2d kp_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d ki_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d kp_d_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d ki_d_ = Eigen::Vector2d::Zero();
  double dt_s_ = 0.0;
  bool configured_ = false;
};

}  // namespace gimbal::ctl
