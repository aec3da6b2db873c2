#include "gimbal/firmware/inner_loop/inner_loop_step.hpp"

#include <cmath>

#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {

namespace {

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

gimbal::Result<void, InnerLoopError> InnerLoopStep::configure(const InnerLoopConfig& config) {
  if (!positive_finite(config.joint_rate_cutoff_hz) || !positive_finite(config.sample_rate_hz)) {
    return std::unexpected(InnerLoopError::kJointRates);
  }
  if (stabilizer_.configure(config.controller, config.model) != ctl::StabilizerStatus::kOk) {
    return std::unexpected(InnerLoopError::kStabilizer);
  }
  if (guidance_.configure(config.guidance) != GuidanceStatus::kOk) {
    return std::unexpected(InnerLoopError::kGuidance);
  }
  joint_rates_ = ctl::JointRateFilter(config.joint_rate_cutoff_hz, config.sample_rate_hz);
  turret_rate_ = ctl::JointRateFilter(config.joint_rate_cutoff_hz, config.sample_rate_hz);
  return {};
}

gimbal::Result<void, InnerLoopError> InnerLoopStep::retune(const ctl::StabilizerConfig& controller,
                                                           const ctl::LinearModel& model) {
  if (stabilizer_.retune(controller, model) != ctl::StabilizerStatus::kOk) {
    return std::unexpected(InnerLoopError::kStabilizer);
  }
  return {};
}

InnerLoopOutput InnerLoopStep::step(const InnerLoopInput& in, EstimatorStep& estimator) {
  InnerLoopOutput out;
  const est::JointAngles& e = in.joints;
  out.joint_rates = joint_rates_.step(e.psi_m_rad, e.theta_m_rad);
  out.psi_t_rate_rad_s = turret_rate_.step(e.psi_t_rad, 0.0).psi_m_rad_s;

  // Eq. (4): the roll rate of m from the INS p, q (zero without valid rates), the encoders
  // and r_m.
  const bool ins_rates = in.ins.rates_valid;
  const est::Vec3 w_b_0_b =
      ins_rates ? est::Vec3(in.ins.p_rad_s, in.ins.q_rad_s, in.ins.r_rad_s) : est::Vec3::Zero();
  const double p_m = est::roll_rate_from_kinematics(w_b_0_b.x(), w_b_0_b.y(), in.dtg_r_rad_s, e);
  const est::Vec3 raw(p_m, in.dtg_q_rad_s, in.dtg_r_rad_s);
  out.raw_w_m_0_m_rad_s = raw;
  estimator.integrate(raw, in.dt_ns, ins_rates, in.missed_var_rad2);

  const est::AttitudeBiasEkf& ekf = estimator.ekf();
  const bool aligned = estimator.fusion().aligned();
  out.loop_w_m_0_m_rad_s =
      in.bias_correction && aligned ? ekf.corrected_rate(raw, e.theta_m_rad) : raw;

  if (!in.torque_enabled) {
    stabilizer_.reset();
    guidance_.reset();
    return out;
  }

  GuidanceInput gi;
  gi.mode = in.mode;
  gi.earth_fixed = in.earth_fixed;
  gi.dt_s = est::units::seconds(in.dt_ns);
  gi.time_s = in.time_s;
  gi.attitude_valid = aligned;
  gi.C_n_m_hat = ekf.C_n_m();
  gi.joints = e;
  gi.psi_t_rate_rad_s = out.psi_t_rate_rad_s;
  gi.ins_rates_valid = ins_rates;
  gi.w_b_0_b_rad_s = w_b_0_b;
  gi.ins_attitude_valid = in.ins.attitude_valid;
  gi.C_n_b = in.ins.C_n_b;
  gi.slew_q_rad_s = in.slew_q_rad_s;
  gi.slew_r_rad_s = in.slew_r_rad_s;
  gi.cage_psi_m_rad = in.cage_psi_m_rad;
  gi.cage_theta_m_rad = in.cage_theta_m_rad;
  out.setpoint = guidance_.step(gi);

  ctl::StabilizerInput si;
  si.q_m_rad_s = out.loop_w_m_0_m_rad_s.y();
  si.r_m_rad_s = out.loop_w_m_0_m_rad_s.z();
  si.q_md_rad_s = out.setpoint.q_md_rad_s;
  si.r_md_rad_s = out.setpoint.r_md_rad_s;
  si.psi_m_rad = e.psi_m_rad;
  si.theta_m_rad = e.theta_m_rad;
  si.psi_m_rate_rad_s = out.joint_rates.psi_m_rad_s;
  si.theta_m_rate_rad_s = out.joint_rates.theta_m_rad_s;
  out.torque = stabilizer_.step(si);
  return out;
}

}  // namespace gimbal::fw
