// Steps both closed-loop runners take the same way: the stabilizer's input from the corrected
// rates and the encoders, the plant advanced over one inner period, and the divergence
// message. Host-only.
#pragma once

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <utility>
#include <vector>

#include "gimbal/control/joint_rate_filter.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/plant/integrator.hpp"

namespace gimbal::loop {

/// Fault times (scenario seconds), sorted and consumed in order: count(t) is how many are due
/// at t (1 ps tolerance) and not counted before.
class DueTimes {
 public:
  explicit DueTimes(std::vector<double> times_s) : times_(std::move(times_s)) {
    std::sort(times_.begin(), times_.end());
  }
  [[nodiscard]] int count(double t_s) {
    int n = 0;
    while (next_ < times_.size() && times_[next_] <= t_s + 1e-12) {
      ++next_;
      ++n;
    }
    return n;
  }

 private:
  std::vector<double> times_;
  std::size_t next_ = 0;
};

[[nodiscard]] inline std::string diverged(double t_s, const char* what) {
  return fmt::format("simulation diverged at t = {:.4f} s: {} is not finite", t_s, what);
}

/// Eq. (32)'s inputs: the bias-corrected q_m, r_m, the encoder angles and the joint rates.
[[nodiscard]] inline ctl::StabilizerInput stabilizer_input(const est::Vec3& w_loop_rad_s,
                                                           const est::JointAngles& encoders,
                                                           const ctl::JointRateEstimate& rates) {
  ctl::StabilizerInput in;
  in.q_m_rad_s = w_loop_rad_s.y();
  in.r_m_rad_s = w_loop_rad_s.z();
  in.psi_m_rad = encoders.psi_m_rad;
  in.theta_m_rad = encoders.theta_m_rad;
  in.psi_m_rate_rad_s = rates.psi_m_rad_s;
  in.theta_m_rate_rad_s = rates.theta_m_rad_s;
  return in;
}

/// The plant from t over `substeps` RK4 steps of h with the torque held; false when the state
/// is no longer finite.
template <typename BaseAt>
[[nodiscard]] bool advance_plant(const plant::GimbalDynamics& dyn, plant::GimbalState& state,
                                 double t_s, double h_s, int substeps,
                                 const plant::JointTorques& torque, BaseAt&& base_at) {
  for (int i = 0; i < substeps; ++i) {
    state = plant::rk4_step(dyn, state, t_s + i * h_s, h_s, torque, base_at);
  }
  return std::isfinite(state.psi_m_rad) && std::isfinite(state.theta_m_rad) &&
         std::isfinite(state.psi_m_rate_rad_s) && std::isfinite(state.theta_m_rate_rad_s);
}

}  // namespace gimbal::loop
