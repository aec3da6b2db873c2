#include "gimbal/plant/drive_train.hpp"

#include <cmath>
#include <numbers>

namespace gimbal::sim::plant {

TorsionalMode for_mode(double frequency_hz, double zeta, double rotor_inertia_kg_m2,
                       double joint_inertia_kg_m2) {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const double j_e = 1.0 / (1.0 / rotor_inertia_kg_m2 + 1.0 / joint_inertia_kg_m2);
  return {.rotor_inertia_kg_m2 = rotor_inertia_kg_m2,
          .stiffness_N_m_rad = w * w * j_e,
          .damping_N_m_s_rad = 2.0 * zeta * w * j_e};
}

double mode_frequency_hz(const TorsionalMode& m, double joint_inertia_kg_m2) {
  return std::sqrt(m.stiffness_N_m_rad *
                   (1.0 / m.rotor_inertia_kg_m2 + 1.0 / joint_inertia_kg_m2)) /
         (2.0 * std::numbers::pi);
}

JointTorques joint_torques(const DriveTrain& d, const DriveState& s, const JointTorques& motor) {
  auto shaft = [&](const TorsionalMode& m, std::size_t i, double tau_motor) {
    return m.flexible()
               ? m.stiffness_N_m_rad * s.twist_rad[i] + m.damping_N_m_s_rad * s.twist_rate_rad_s[i]
               : tau_motor;
  };
  return {shaft(d.azimuth, 0, motor.tau_a_N_m), shaft(d.elevation, 1, motor.tau_e_N_m)};
}

double mechanical_energy_fixed_base_J(const GimbalDynamics& dyn, const DriveTrain& d,
                                      const PlantState& s, const BaseMotion& base) {
  double e = dyn.mechanical_energy_fixed_base_J(s.gimbal, base);
  const std::array<const TorsionalMode*, 2> modes = {&d.azimuth, &d.elevation};
  const std::array<double, 2> joint_rates = {s.gimbal.psi_m_rate_rad_s,
                                             s.gimbal.theta_m_rate_rad_s};
  for (std::size_t i = 0; i < 2; ++i) {
    if (modes[i]->flexible()) {
      const double rotor_rate = joint_rates[i] + s.drive.twist_rate_rad_s[i];
      e += 0.5 * modes[i]->rotor_inertia_kg_m2 * rotor_rate * rotor_rate +
           0.5 * modes[i]->stiffness_N_m_rad * s.drive.twist_rad[i] * s.drive.twist_rad[i];
    }
  }
  return e;
}

}  // namespace gimbal::sim::plant
