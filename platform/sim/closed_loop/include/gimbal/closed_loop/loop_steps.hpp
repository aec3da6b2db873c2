// What the closed-loop runners and the simulated board share: the plant advanced over one
// inner period, and the divergence message. Host-only.
#pragma once

#include <cmath>
#include <cstddef>
#include <fmt/format.h>
#include <string>

#include "gimbal/plant/integrator.hpp"

namespace gimbal::sim::closed_loop {

[[nodiscard]] inline std::string diverged(double t_s, const char* what) {
  return fmt::format("simulation diverged at t = {:.4f} s: {} is not finite", t_s, what);
}

/// The plant and its drive train (drive_train.hpp) from t over `substeps` RK4 steps of h with
/// the motor torques held; false when the state is no longer finite.
template <typename BaseAt>
[[nodiscard]] bool advance_plant(const sim::plant::GimbalDynamics& dyn,
                                 const sim::plant::DriveTrain& drive,
                                 sim::plant::GimbalState& state,
                                 sim::plant::DriveState& drive_state, double t_s, double h_s,
                                 int substeps, const sim::plant::JointTorques& torque,
                                 BaseAt&& base_at) {
  sim::plant::PlantState s{state, drive_state};
  for (int i = 0; i < substeps; ++i) {
    s = sim::plant::rk4_step(dyn, drive, s, t_s + i * h_s, h_s, torque, base_at);
  }
  state = s.gimbal;
  drive_state = s.drive;
  bool finite = std::isfinite(state.psi_m_rad) && std::isfinite(state.theta_m_rad) &&
                std::isfinite(state.psi_m_rate_rad_s) && std::isfinite(state.theta_m_rate_rad_s);
  for (std::size_t i = 0; i < 2; ++i) {
    finite =
        finite && std::isfinite(s.drive.twist_rad[i]) && std::isfinite(s.drive.twist_rate_rad_s[i]);
  }
  return finite;
}

}  // namespace gimbal::sim::closed_loop
