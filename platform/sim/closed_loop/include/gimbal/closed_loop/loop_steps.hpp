// What the closed-loop runners and the simulated board share: the plant advanced over one
// inner period, and the divergence message. Host-only.
#pragma once

#include <cmath>
#include <fmt/format.h>
#include <string>

#include "gimbal/plant/integrator.hpp"

namespace gimbal::sim::closed_loop {

[[nodiscard]] inline std::string diverged(double t_s, const char* what) {
  return fmt::format("simulation diverged at t = {:.4f} s: {} is not finite", t_s, what);
}

/// The plant from t over `substeps` RK4 steps of h with the torque held; false when the state
/// is no longer finite.
template <typename BaseAt>
[[nodiscard]] bool advance_plant(const sim::plant::GimbalDynamics& dyn,
                                 sim::plant::GimbalState& state, double t_s, double h_s,
                                 int substeps, const sim::plant::JointTorques& torque,
                                 BaseAt&& base_at) {
  for (int i = 0; i < substeps; ++i) {
    state = sim::plant::rk4_step(dyn, state, t_s + i * h_s, h_s, torque, base_at);
  }
  return std::isfinite(state.psi_m_rad) && std::isfinite(state.theta_m_rad) &&
         std::isfinite(state.psi_m_rate_rad_s) && std::isfinite(state.theta_m_rate_rad_s);
}

}  // namespace gimbal::sim::closed_loop
