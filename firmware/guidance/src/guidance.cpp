// Guidance set-point laws (docs/firmware/guidance.md derives each one).
#include "gimbal/firmware/guidance/guidance.hpp"

#include <cmath>
#include <numbers>

#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {
namespace {

using est::Mat3;
using est::Vec2;
using est::Vec3;

constexpr double kPi = std::numbers::pi;

[[nodiscard]] bool finite(double v) { return std::isfinite(v); }

/// Scales v down to norm <= limit (keeps its direction); sets `limited` when it did.
[[nodiscard]] Vec2 clamp_norm(const Vec2& v, double limit, bool& limited) {
  const double n = v.norm();
  if (n > limit) {
    limited = true;
    return v * (limit / n);
  }
  return v;
}

using est::wrap_pi;

[[nodiscard]] bool is_rotation(const Mat3& c) {
  if (!c.allFinite()) {
    return false;
  }
  constexpr double kTol = 1e-3;
  return (c.transpose() * c - Mat3::Identity()).cwiseAbs().maxCoeff() < kTol &&
         c.determinant() > 0.0;
}

}  // namespace

Guidance::Guidance() { static_cast<void>(configure(GuidanceConfig{})); }

GuidanceStatus Guidance::configure(const GuidanceConfig& c) {
  reset();
  const bool all_finite = finite(c.slew_max_rate_rad_s) && finite(c.slew_max_accel_rad_s2) &&
                          finite(c.cage_gain_1_s) && finite(c.cage_max_rate_rad_s) &&
                          finite(c.hold_gain_1_s) && finite(c.hold_integral_gain_1_s2) &&
                          finite(c.hold_max_rate_rad_s) && finite(c.hold_max_accel_rad_s2) &&
                          finite(c.latitude_rad) && finite(c.earth_rate_rad_s) &&
                          finite(c.max_dt_s);
  const bool ok = all_finite && c.slew_max_rate_rad_s > 0.0 && c.slew_max_accel_rad_s2 > 0.0 &&
                  c.cage_gain_1_s > 0.0 && c.cage_max_rate_rad_s > 0.0 && c.hold_gain_1_s > 0.0 &&
                  c.hold_integral_gain_1_s2 >= 0.0 && c.hold_max_rate_rad_s > 0.0 &&
                  c.hold_max_accel_rad_s2 > 0.0 && std::abs(c.latitude_rad) <= 0.5 * kPi &&
                  c.earth_rate_rad_s >= 0.0 && c.max_dt_s > 0.0 &&
                  c.cage_gain_1_s * c.max_dt_s <= 1.0 && c.hold_gain_1_s * c.max_dt_s <= 1.0;
  configured_ = ok;
  status_ = ok ? GuidanceStatus::kOk : GuidanceStatus::kBadConfig;
  if (ok) {
    config_ = c;
  }
  return status_;
}

void Guidance::reset() {
  has_last_ = false;
  last_mode_ = GuidanceMode::kStabilize;
  last_time_s_ = 0.0;
  slew_rate_rad_s_ = Vec2::Zero();
  hold_engaged_ = false;
  hold_earth_fixed_ = false;
  hold_epoch_s_ = 0.0;
  hold_ref_epoch_n_ = Vec3::Zero();
  hold_ref_now_n_ = Vec3::Zero();
  hold_error_rad_ = Vec2::Zero();
  hold_integral_rad_s_ = Vec2::Zero();
  hold_output_rad_s_ = Vec2::Zero();
}

Vec3 Guidance::earth_rate_n() const {
  return config_.earth_rate_rad_s *
         Vec3(std::cos(config_.latitude_rad), 0.0, -std::sin(config_.latitude_rad));
}

Vec3 Guidance::hold_reference_n() const { return hold_engaged_ ? hold_ref_now_n_ : Vec3::Zero(); }

bool Guidance::input_ok(const GuidanceInput& in) const {
  if (static_cast<std::uint8_t>(in.mode) > static_cast<std::uint8_t>(GuidanceMode::kCage)) {
    return false;
  }
  if (!finite(in.dt_s) || in.dt_s <= 0.0 || in.dt_s > config_.max_dt_s || !finite(in.time_s)) {
    return false;
  }
  if (has_last_ && in.time_s < last_time_s_) {
    return false;
  }
  if (!finite(in.joints.psi_t_rad) || !finite(in.joints.psi_m_rad) ||
      !finite(in.joints.theta_m_rad) || !finite(in.psi_t_rate_rad_s) || !finite(in.slew_q_rad_s) ||
      !finite(in.slew_r_rad_s) || !finite(in.cage_psi_m_rad) || !finite(in.cage_theta_m_rad)) {
    return false;
  }
  if (in.attitude_valid && !is_rotation(in.C_n_m_hat)) {
    return false;
  }
  if (in.ins_rates_valid && !in.w_b_0_b_rad_s.allFinite()) {
    return false;
  }
  if (in.ins_attitude_valid && !in.C_n_b.allFinite()) {
    return false;
  }
  return true;
}

Vec3 Guidance::reference_n_at(double time_s) const {
  if (hold_earth_fixed_) {
    return hold_ref_epoch_n_;  // fixed in n
  }
  // Fixed in 0: l_n(t) = C_n_0(t) l_0, C_n_0(t) = exp(-[w_n_0_n x] (t - t0)) C_n_0(t0).
  return est::exp_so3(-earth_rate_n() * (time_s - hold_epoch_s_)) * hold_ref_epoch_n_;
}

Vec2 Guidance::hold_law(const GuidanceInput& in, const Mat3& C_m_n, bool& limited) {
  if (!hold_engaged_) {  // engage: capture the sight line as the estimator sees it now
    hold_engaged_ = true;
    hold_earth_fixed_ = in.earth_fixed;
    hold_epoch_s_ = in.time_s;
    hold_ref_epoch_n_ = in.C_n_m_hat.col(0).normalized();
    hold_integral_rad_s_ = Vec2::Zero();
    hold_output_rad_s_ = Vec2::Zero();
  } else if (in.earth_fixed != hold_earth_fixed_) {
    // Switching the reference type re-bases it where it is now: no jump of the reference.
    hold_ref_epoch_n_ = reference_n_at(in.time_s);
    hold_epoch_s_ = in.time_s;
    hold_earth_fixed_ = in.earth_fixed;
  }
  hold_ref_now_n_ = reference_n_at(in.time_s);

  // Pointing error: the rotation (about y_m, z_m) taking x_m onto l_ref_m, x_m x l_ref_m =
  // [0, -l_z, l_y], scaled to the exact angle.
  const Vec3 l_m = C_m_n * hold_ref_now_n_;
  const double s = std::hypot(l_m.y(), l_m.z());
  const double angle = std::atan2(s, l_m.x());
  const double scale = s > 1e-12 ? angle / s : 1.0;
  hold_error_rad_ = scale * Vec2(-l_m.z(), l_m.y());

  // Feed-forward: the reference turns in n at w_ref_n; the sight must turn w.r.t. 0 at
  // w_ref_n + w_n_0_n: C_m_n w_n_0_n earth-fixed (w_ref = 0), zero inertial (w_ref = -w_n_0_n).
  const Vec3 w_ie_n = earth_rate_n();
  const Vec3 w_ref_n = hold_earth_fixed_ ? Vec3::Zero() : Vec3(-w_ie_n);
  const Vec3 ff_m = C_m_n * (w_ref_n + w_ie_n);

  bool rate_limited = false;
  bool accel_limited = false;
  const Vec2 u_raw = config_.hold_gain_1_s * hold_error_rad_ + hold_integral_rad_s_;
  const Vec2 u_rate = clamp_norm(u_raw, config_.hold_max_rate_rad_s, rate_limited);
  hold_output_rad_s_ += clamp_norm(u_rate - hold_output_rad_s_,
                                   config_.hold_max_accel_rad_s2 * in.dt_s, accel_limited);
  if (!rate_limited) {  // conditional integration: no windup while rate-limited
    bool unused = false;
    hold_integral_rad_s_ = clamp_norm(
        hold_integral_rad_s_ + config_.hold_integral_gain_1_s2 * in.dt_s * hold_error_rad_,
        config_.hold_max_rate_rad_s, unused);
  }
  limited = rate_limited || accel_limited;
  return ff_m.tail<2>() + hold_output_rad_s_;
}

Vec2 Guidance::slew_law(const GuidanceInput& in, bool& limited) {
  bool rate_limited = false;
  bool accel_limited = false;
  const Vec2 target =
      clamp_norm(Vec2(in.slew_q_rad_s, in.slew_r_rad_s), config_.slew_max_rate_rad_s, rate_limited);
  slew_rate_rad_s_ +=
      clamp_norm(target - slew_rate_rad_s_, config_.slew_max_accel_rad_s2 * in.dt_s, accel_limited);
  limited = rate_limited || accel_limited;
  return slew_rate_rad_s_;
}

Vec2 Guidance::cage_law(const GuidanceInput& in, bool& limited, bool& ff_missing) const {
  const est::JointAngles& j = in.joints;
  const Vec2 joint_error_rad(wrap_pi(in.cage_psi_m_rad - j.psi_m_rad),
                             in.cage_theta_m_rad - j.theta_m_rad);
  const Vec2 joint_rate_rad_s =
      clamp_norm(config_.cage_gain_1_s * joint_error_rad, config_.cage_max_rate_rad_s, limited);

  // Base motion fed forward: w_t_0_t = C_t_b w_b_0_b + psi_t_dot z (eq. 2.a).
  ff_missing = !in.ins_rates_valid;
  const Vec3 w_b_0_b = in.ins_rates_valid ? in.w_b_0_b_rad_s : Vec3::Zero();
  const Vec3 w_t_0_t = est::C_b_t(j).transpose() * w_b_0_b + in.psi_t_rate_rad_s * Vec3::UnitZ();
  // w_m_0_m = C_m_t w_t_0_t + C_m_a [0, 0, psi_m_dot] + [0, theta_m_dot, 0] (eqs. 2.c, 3.a).
  const Vec3 w_m_0_m = est::C_t_m(j).transpose() * w_t_0_t +
                       est::C_a_m(j).transpose() * (joint_rate_rad_s(0) * Vec3::UnitZ()) +
                       joint_rate_rad_s(1) * Vec3::UnitY();
  return w_m_0_m.tail<2>();
}

RateSetpoint Guidance::step(const GuidanceInput& in) {
  RateSetpoint out;
  if (!configured_) {
    status_ = GuidanceStatus::kBadConfig;
    return out;
  }
  if (!input_ok(in)) {
    status_ = GuidanceStatus::kBadInput;
    return out;
  }

  if (!has_last_ || in.mode != last_mode_) {
    slew_rate_rad_s_ = Vec2::Zero();  // every entry into SLEW ramps up from zero
    if (in.mode != GuidanceMode::kHold) {
      hold_engaged_ = false;
      hold_ref_now_n_ = Vec3::Zero();
      hold_error_rad_ = Vec2::Zero();
      hold_integral_rad_s_ = Vec2::Zero();
      hold_output_rad_s_ = Vec2::Zero();
    }
  }
  has_last_ = true;
  last_mode_ = in.mode;
  last_time_s_ = in.time_s;
  status_ = GuidanceStatus::kOk;

  const bool needs_attitude =
      in.mode == GuidanceMode::kHold || (in.earth_fixed && in.mode != GuidanceMode::kCage);
  if (needs_attitude && !in.attitude_valid) {
    status_ = GuidanceStatus::kNoAttitude;
  }
  const Mat3 C_m_n = in.C_n_m_hat.transpose();
  const Vec2 earth_ff = (in.earth_fixed && in.attitude_valid)
                            ? Vec2((C_m_n * earth_rate_n()).tail<2>())
                            : Vec2(Vec2::Zero());

  Vec2 w = Vec2::Zero();
  bool limited = false;
  switch (in.mode) {
    case GuidanceMode::kStabilize:
      w = earth_ff;
      break;
    case GuidanceMode::kHold:
      if (in.attitude_valid) {
        w = hold_law(in, C_m_n, limited);
      } else if (hold_engaged_) {
        // The loop is open: the reference runs on, the integrator is frozen, and the correction
        // restarts from zero (what the stabilizer gets now) under the acceleration limit.
        hold_ref_now_n_ = reference_n_at(in.time_s);
        hold_output_rad_s_ = Vec2::Zero();
      }
      break;
    case GuidanceMode::kSlew:
      w = slew_law(in, limited) + earth_ff;
      break;
    case GuidanceMode::kCage:
      w = cage_law(in, limited, out.feedforward_missing);
      break;
  }
  out.q_md_rad_s = w(0);
  out.r_md_rad_s = w(1);
  out.limited = limited;
  return out;
}

}  // namespace gimbal::fw
