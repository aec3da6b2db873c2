// Definition of rk4_step (declared in integrator.hpp; include that header, not this one).
//
// Classic fourth-order Runge-Kutta on x = [psi_m, theta_m, psi_m_dot, theta_m_dot]:
//   k1 = f(x, t), k2 = f(x + h/2 k1, t + h/2), k3 = f(x + h/2 k2, t + h/2), k4 = f(x + h k3, t + h)
//   x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
// base_at is called exactly three times per step, in time order: at t, at t + h/2 (its result
// serves k2 and k3) and at t + h. The torques u are held over the whole step.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "gimbal/plant/gimbal_dynamics.hpp"

namespace gimbal::sim::plant {
namespace detail {

/// f(x): the state's time derivative, stored in the same four fields.
[[nodiscard]] inline GimbalState state_rate(const GimbalDynamics& dyn, const GimbalState& s,
                                            const BaseMotion& base, const JointTorques& u) {
  const JointAccelerations qdd = dyn.accelerations(s, base, u);
  return {s.psi_m_rate_rad_s, s.theta_m_rate_rad_s, qdd.psi_m_rad_s2, qdd.theta_m_rad_s2};
}

/// s + h * d, field by field.
[[nodiscard]] inline GimbalState advance(const GimbalState& s, const GimbalState& d, double h_s) {
  return {s.psi_m_rad + h_s * d.psi_m_rad, s.theta_m_rad + h_s * d.theta_m_rad,
          s.psi_m_rate_rad_s + h_s * d.psi_m_rate_rad_s,
          s.theta_m_rate_rad_s + h_s * d.theta_m_rate_rad_s};
}

/// The time derivative of the gimbal with its drive train, in the same fields.
[[nodiscard]] inline PlantState plant_rate(const GimbalDynamics& dyn, const DriveTrain& drive,
                                           const PlantState& s, const BaseMotion& base,
                                           const JointTorques& motor) {
  const JointTorques shaft = joint_torques(drive, s.drive, motor);
  const JointAccelerations qdd = dyn.accelerations(s.gimbal, base, shaft);
  PlantState d;
  d.gimbal = {s.gimbal.psi_m_rate_rad_s, s.gimbal.theta_m_rate_rad_s, qdd.psi_m_rad_s2,
              qdd.theta_m_rad_s2};
  const std::array<const TorsionalMode*, 2> modes = {&drive.azimuth, &drive.elevation};
  const std::array<double, 2> tau_motor = {motor.tau_a_N_m, motor.tau_e_N_m};
  const std::array<double, 2> tau_shaft = {shaft.tau_a_N_m, shaft.tau_e_N_m};
  const std::array<double, 2> q_dd = {qdd.psi_m_rad_s2, qdd.theta_m_rad_s2};
  for (std::size_t i = 0; i < 2; ++i) {
    if (modes[i]->flexible()) {
      d.drive.twist_rad[i] = s.drive.twist_rate_rad_s[i];
      d.drive.twist_rate_rad_s[i] =
          (tau_motor[i] - tau_shaft[i]) / modes[i]->rotor_inertia_kg_m2 - q_dd[i];
    }
  }
  return d;
}

[[nodiscard]] inline PlantState advance(const PlantState& s, const PlantState& d, double h_s) {
  PlantState out{advance(s.gimbal, d.gimbal, h_s), s.drive};
  for (std::size_t i = 0; i < 2; ++i) {
    out.drive.twist_rad[i] += h_s * d.drive.twist_rad[i];
    out.drive.twist_rate_rad_s[i] += h_s * d.drive.twist_rate_rad_s[i];
  }
  return out;
}

}  // namespace detail

template <typename BaseAt>
PlantState rk4_step(const GimbalDynamics& dyn, const DriveTrain& drive, const PlantState& s,
                    double t_s, double h_s, const JointTorques& motor, BaseAt&& base_at) {
  if (!drive.flexible()) {
    return {rk4_step(dyn, s.gimbal, t_s, h_s, motor, base_at), s.drive};
  }
  const double half_h_s = 0.5 * h_s;
  // NOLINTBEGIN(performance-unnecessary-copy-initialization)
  const BaseMotion base_0 = base_at(t_s);
  const BaseMotion base_mid = base_at(t_s + half_h_s);
  const BaseMotion base_1 = base_at(t_s + h_s);
  // NOLINTEND(performance-unnecessary-copy-initialization)
  using detail::advance;
  using detail::plant_rate;
  const PlantState k1 = plant_rate(dyn, drive, s, base_0, motor);
  const PlantState k2 = plant_rate(dyn, drive, advance(s, k1, half_h_s), base_mid, motor);
  const PlantState k3 = plant_rate(dyn, drive, advance(s, k2, half_h_s), base_mid, motor);
  const PlantState k4 = plant_rate(dyn, drive, advance(s, k3, h_s), base_1, motor);
  // x + h/6 (k1 + 2 k2 + 2 k3 + k4), as advance() steps of the weighted sum.
  PlantState sum = k1;
  auto add = [&sum](const PlantState& k, double w) {
    sum.gimbal = detail::advance(sum.gimbal, k.gimbal, w);
    for (std::size_t i = 0; i < 2; ++i) {
      sum.drive.twist_rad[i] += w * k.drive.twist_rad[i];
      sum.drive.twist_rate_rad_s[i] += w * k.drive.twist_rate_rad_s[i];
    }
  };
  add(k2, 2.0);
  add(k3, 2.0);
  add(k4, 1.0);
  return advance(s, sum, h_s / 6.0);
}

template <typename BaseAt>
GimbalState rk4_step(const GimbalDynamics& dyn, const GimbalState& s, double t_s, double h_s,
                     const JointTorques& u, BaseAt&& base_at) {
  static_assert(std::is_convertible_v<std::invoke_result_t<BaseAt&, double>, BaseMotion>,
                "base_at(t_s) must return a BaseMotion");
  const double half_h_s = 0.5 * h_s;
  // Copies on purpose: base_at may return a reference to one buffer that each call rewrites.
  // NOLINTBEGIN(performance-unnecessary-copy-initialization)
  const BaseMotion base_0 = base_at(t_s);
  const BaseMotion base_mid = base_at(t_s + half_h_s);
  const BaseMotion base_1 = base_at(t_s + h_s);
  // NOLINTEND(performance-unnecessary-copy-initialization)

  const GimbalState k1 = detail::state_rate(dyn, s, base_0, u);
  const GimbalState k2 = detail::state_rate(dyn, detail::advance(s, k1, half_h_s), base_mid, u);
  const GimbalState k3 = detail::state_rate(dyn, detail::advance(s, k2, half_h_s), base_mid, u);
  const GimbalState k4 = detail::state_rate(dyn, detail::advance(s, k3, h_s), base_1, u);

  const double w = h_s / 6.0;
  return {s.psi_m_rad + w * (k1.psi_m_rad + 2.0 * (k2.psi_m_rad + k3.psi_m_rad) + k4.psi_m_rad),
          s.theta_m_rad +
              w * (k1.theta_m_rad + 2.0 * (k2.theta_m_rad + k3.theta_m_rad) + k4.theta_m_rad),
          s.psi_m_rate_rad_s +
              w * (k1.psi_m_rate_rad_s + 2.0 * (k2.psi_m_rate_rad_s + k3.psi_m_rate_rad_s) +
                   k4.psi_m_rate_rad_s),
          s.theta_m_rate_rad_s +
              w * (k1.theta_m_rate_rad_s + 2.0 * (k2.theta_m_rate_rad_s + k3.theta_m_rate_rad_s) +
                   k4.theta_m_rate_rad_s)};
}

}  // namespace gimbal::sim::plant
