// The drive train between each motor and its gimbal: rigid (the paper's plant, the default), or
// a two-mass torsional model, with the motor's rotor driving the gimbal through a shaft.
//
// Two-mass model of one axis, with theta_r the rotor's angle relative to the body that carries
// its stator (the base for azimuth, the azimuth gimbal for elevation), q the gimbal's joint
// angle, and the twist delta = theta_r - q:
//
//     J_r theta_r_dd = tau_motor - tau_shaft,      tau_shaft = k delta + c delta_dot
//     M q_dd + h(q, q_dot, base) = tau_shaft - B_f q_dot        (gimbal_dynamics.hpp)
//
// It is what Lagrange's equations give for T = T_gimbal + J_r theta_r_dot^2 / 2 and
// V = V_gimbal + k delta^2 / 2 with tau_motor on theta_r: the rotor spins about its own axis
// only, its reaction on the stator body and the gyroscopic coupling of its spin to that body's
// rotation are left out (a motor's rotor is a small inertia next to the payload's). Energy is
// then conserved exactly with c = B_f = 0 on a fixed base (mechanical_energy_J()).
//
// The mode: with the joint held by its inertia alone, the twist oscillates at
// w = sqrt(k (1 / J_r + 1 / J_p)) with damping ratio zeta = c / (2 w J_e), J_e = 1 / (1 / J_r +
// 1 / J_p), J_p the joint's inertia (the mass matrix's diagonal); for_mode() sets k and c for a
// wanted frequency and damping. An axis with stiffness 0 is rigid: the motor torque is the
// joint's, and its twist stays 0. Portable (no heap).
#pragma once

#include <array>

#include "gimbal/plant/gimbal_dynamics.hpp"

namespace gimbal::sim::plant {

struct TorsionalMode {
  double rotor_inertia_kg_m2 = 0.0;  ///< J_r about the joint axis
  double stiffness_N_m_rad = 0.0;    ///< k; 0: a rigid axis
  double damping_N_m_s_rad = 0.0;    ///< c
  [[nodiscard]] bool flexible() const { return stiffness_N_m_rad > 0.0; }
  bool operator==(const TorsionalMode&) const = default;
};

/// The shaft of a mode at frequency_hz with damping ratio zeta, for a rotor of J_r on a joint
/// of inertia J_p.
[[nodiscard]] TorsionalMode for_mode(double frequency_hz, double zeta, double rotor_inertia_kg_m2,
                                     double joint_inertia_kg_m2);
/// The undamped mode frequency of m on a joint of inertia J_p, Hz.
[[nodiscard]] double mode_frequency_hz(const TorsionalMode& m, double joint_inertia_kg_m2);

struct DriveTrain {
  TorsionalMode azimuth;
  TorsionalMode elevation;
  [[nodiscard]] bool flexible() const { return azimuth.flexible() || elevation.flexible(); }
  bool operator==(const DriveTrain&) const = default;
};

/// The twist of each shaft and its rate, [azimuth, elevation].
struct DriveState {
  std::array<double, 2> twist_rad{};
  std::array<double, 2> twist_rate_rad_s{};
};

/// The gimbal and its drive train: what the world integrates.
struct PlantState {
  GimbalState gimbal;
  DriveState drive;
};

/// The torques the shafts put on the joints (the motor torques on a rigid axis).
[[nodiscard]] JointTorques joint_torques(const DriveTrain& d, const DriveState& s,
                                         const JointTorques& motor);

/// The gimbal's mechanical energy on a fixed base (mechanical_energy_fixed_base_J) plus the
/// rotors' kinetic and the shafts' elastic energy.
[[nodiscard]] double mechanical_energy_fixed_base_J(const GimbalDynamics& dyn, const DriveTrain& d,
                                                    const PlantState& s, const BaseMotion& base);

}  // namespace gimbal::sim::plant
