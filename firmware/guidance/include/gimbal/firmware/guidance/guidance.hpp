// Guidance: the inertial-rate set-points q_md, r_md of the stabilizer (control/stabilizer.hpp)
// for each mode, computed at the inner rate. Derivation: docs/firmware/guidance.md.
//
// Frames and signs are those of docs/conventions.md: C_x_y maps y-frame vectors into x, the
// sight line is the x axis of m, w_n_0_n = Omega_e [cos L, 0, -sin L] (NED), the estimator's
// attitude C_n_m_hat is C^(n,m). The set-point is the y, z part of a desired w_m_0_m:
//
//   STABILIZE, inertial      w_d = 0                                   (the paper's loop)
//   STABILIZE, earth-fixed   w_d = C_m_n w_n_0_n                       (sight fixed in n)
//   HOLD                     w_d = C_m_n (w_ref_n + w_n_0_n) + u_hold
//                            w_ref_n = 0 (earth-fixed) or -w_n_0_n (inertial), so the
//                            feed-forward is C_m_n w_n_0_n or 0; u_hold = PI on the pointing
//                            error e = angle * unit(x_m x l_ref_m), l_ref_m = C_m_n_hat l_ref_n,
//                            rate limited (norm) and acceleration limited.
//   SLEW                     w_d = ramp(operator command) [+ C_m_n w_n_0_n when earth-fixed]
//   CAGE                     w_d = C_m_t w_t_0_t + C_m_a [0 0 psi_m_dot_c] + [0 theta_m_dot_c 0],
//                            w_t_0_t = C_t_b w_b_0_b + [0 0 psi_t_dot],
//                            [psi_m_dot_c, theta_m_dot_c] = limit(K_c (joint_cmd - joint)).
//
// Rate and acceleration limits act on the 2-vector's Euclidean norm, so a limited command keeps
// its direction. HOLD or earth-fixed without a valid attitude falls back to zero inertial rate
// (the operator part of SLEW is kept) and reports kNoAttitude. Bad input (non-finite, dt <= 0 or
// above max_dt_s, time going backwards, an attitude that is not a rotation, an unknown mode)
// gives kBadInput and zero set-points, and changes no state except last_status().
//
// Pure: no clock (dt_s and time_s are passed in), no I/O, no heap, no exceptions.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "gimbal/estimator/frames.hpp"
#include "gimbal/estimator/rotation.hpp"

namespace gimbal::est {
using Vec2 = Eigen::Vector2d;  // same alias may be declared by the estimator; redeclaring is legal
}  // namespace gimbal::est

namespace gimbal::fw {

struct GuidanceConfig {
  double slew_max_rate_rad_s = 1.0;     ///< |operator rate| limit (norm of q, r)
  double slew_max_accel_rad_s2 = 10.0;  ///< |d/dt operator rate| limit
  double cage_gain_1_s = 5.0;           ///< joint-angle loop gain
  double cage_max_rate_rad_s = 0.5;     ///< |joint rate command| limit (norm)
  /// HOLD outer loop: PI, K_p = hold_gain, K_i = hold_integral_gain. The defaults give a double
  /// real pole at 0.1 rad/s (0.016 Hz): 6000 times below the inner loop's 628 rad/s, ten times
  /// slower than the EKF's bias convergence (about 1 s), delay margin 6.5 s against the 5 ms of
  /// the 200 Hz estimator; noise bandwidth 0.06 Hz, so the sight takes about 3 % of the
  /// estimate's per-update noise (docs/firmware/guidance.md).
  double hold_gain_1_s = 0.2;
  double hold_integral_gain_1_s2 = 0.01;  ///< 0: proportional only (steady error b / K_p)
  double hold_max_rate_rad_s = 3.4906585039886591e-3;    ///< 0.2 deg/s, 7x a 100 deg/h bias
  double hold_max_accel_rad_s2 = 8.7266462599716478e-3;  ///< 0.5 deg/s^2
  double latitude_rad = 0.0;
  double earth_rate_rad_s = 7.292115e-5;  ///< 0 turns the earth rate off (simulations)
  double max_dt_s = 0.1;  ///< a step with a longer dt is refused (discrete-loop stability)
};

enum class GuidanceMode : std::uint8_t { kStabilize, kHold, kSlew, kCage };

struct GuidanceInput {
  GuidanceMode mode = GuidanceMode::kStabilize;
  bool earth_fixed = false;  ///< hold the ground (n) instead of inertial space
  double dt_s = 0.0;         ///< since the previous step, > 0
  double time_s = 0.0;       ///< monotonic, for the inertial hold reference
  bool attitude_valid = false;
  est::Mat3 C_n_m_hat = est::Mat3::Identity();  ///< estimator
  est::JointAngles joints{};                    ///< encoders
  double psi_t_rate_rad_s = 0.0;                ///< turret joint rate (encoder)
  bool ins_rates_valid = false;
  est::Vec3 w_b_0_b_rad_s = est::Vec3::Zero();  ///< INS body inertial rates, in b
  bool ins_attitude_valid = false;
  est::Mat3 C_n_b = est::Mat3::Identity();  ///< INS Euler angles (not needed by any law yet)
  double slew_q_rad_s = 0.0;                ///< operator, about y_m
  double slew_r_rad_s = 0.0;                ///< operator, about z_m
  double cage_psi_m_rad = 0.0;              ///< commanded azimuth joint angle
  double cage_theta_m_rad = 0.0;            ///< commanded elevation joint angle
};

struct RateSetpoint {
  double q_md_rad_s = 0.0;  ///< desired inertial rate of m about y_m
  double r_md_rad_s = 0.0;  ///< desired inertial rate of m about z_m
  bool limited = false;     ///< a rate or acceleration limit changed the mode's command
  /// CAGE without valid INS rates: the base motion is not fed forward (the joint loop still
  /// converges, with a lag error of base rate / cage_gain).
  bool feedforward_missing = false;
};

enum class GuidanceStatus : std::uint8_t {
  kOk,
  kBadConfig,  ///< configure() refused the config; step() outputs zero until a good one
  kBadInput,   ///< this step's input refused: zero set-points, state unchanged
  kNoAttitude  ///< HOLD or earth-fixed without a valid attitude: zero-rate STABILIZE
};

class Guidance {
 public:
  Guidance();  ///< configured with GuidanceConfig{} defaults

  /// Accepts finite values with: rates, accelerations and gains > 0 (hold_integral_gain >= 0),
  /// |latitude| <= pi/2, earth_rate >= 0, max_dt > 0 with cage_gain * max_dt <= 1 and
  /// hold_gain * max_dt <= 1. Resets the state in either case.
  [[nodiscard]] GuidanceStatus configure(const GuidanceConfig& c);
  void reset();  ///< forget the hold reference, the integrator and the slew/limit state
  /// Engages HOLD (captures the reference) on the first step in kHold with a valid attitude
  /// after another mode; leaving kHold disengages it. Leaving kSlew zeroes the slew ramp.
  [[nodiscard]] RateSetpoint step(const GuidanceInput& in);

  [[nodiscard]] GuidanceStatus last_status() const { return status_; }
  [[nodiscard]] bool hold_engaged() const { return hold_engaged_; }
  /// The LOS unit vector held, in n, at the last accepted step's time; zero if not engaged.
  [[nodiscard]] est::Vec3 hold_reference_n() const;
  /// The pointing error the outer loop sees: rotation about y_m, z_m (rad) that takes the sight
  /// line onto the reference; zero when not engaged.
  [[nodiscard]] est::Vec2 hold_error_rad() const { return hold_error_rad_; }
  [[nodiscard]] est::Vec2 hold_integral_rad_s() const { return hold_integral_rad_s_; }
  [[nodiscard]] const GuidanceConfig& config() const { return config_; }

  /// Earth rate in n at the configured latitude: Omega_e [cos L, 0, -sin L].
  [[nodiscard]] est::Vec3 earth_rate_n() const;

 private:
  [[nodiscard]] bool input_ok(const GuidanceInput& in) const;
  [[nodiscard]] est::Vec3 reference_n_at(double time_s) const;
  [[nodiscard]] est::Vec2 hold_law(const GuidanceInput& in, const est::Mat3& C_m_n, bool& limited);
  [[nodiscard]] est::Vec2 slew_law(const GuidanceInput& in, bool& limited);
  [[nodiscard]] est::Vec2 cage_law(const GuidanceInput& in, bool& limited, bool& ff_missing) const;

  GuidanceConfig config_{};
  bool configured_ = false;
  GuidanceStatus status_ = GuidanceStatus::kOk;

  bool has_last_ = false;  ///< a step has been accepted since reset()
  GuidanceMode last_mode_ = GuidanceMode::kStabilize;
  double last_time_s_ = 0.0;

  est::Vec2 slew_rate_rad_s_ = est::Vec2::Zero();  ///< the ramped operator command

  bool hold_engaged_ = false;
  bool hold_earth_fixed_ = false;                   ///< reference type of the current epoch
  double hold_epoch_s_ = 0.0;                       ///< time at which ref_epoch_n_ was taken
  est::Vec3 hold_ref_epoch_n_ = est::Vec3::Zero();  ///< reference in n at the epoch
  est::Vec3 hold_ref_now_n_ = est::Vec3::Zero();
  est::Vec2 hold_error_rad_ = est::Vec2::Zero();
  est::Vec2 hold_integral_rad_s_ = est::Vec2::Zero();
  est::Vec2 hold_output_rad_s_ = est::Vec2::Zero();  ///< last limited correction (accel limit)
};

}  // namespace gimbal::fw
