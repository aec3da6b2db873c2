// Test helper: the linear model x' = A_l x + B_l (u - tau_trim) driven by the Stabilizer under
// a zero-order-hold torque, integrated with fine RK4 between samples; the sensed rates follow
// the kinematics of a stationary level base (eq. 3.a): q_m = theta_m_dot,
// r_m = psi_m_dot cos(theta_m).
#pragma once

#include <cmath>
#include <vector>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"

namespace gimbal::ctl::test {

class LinearPlantSim {
 public:
  explicit LinearPlantSim(const LinearModel& model, int substeps = 20)
      : model_(model), substeps_(substeps) {}

  /// Sensor sample at the current state, with the given inertial rate set-points.
  [[nodiscard]] StabilizerInput sense(double r_md_rad_s, double q_md_rad_s) const {
    StabilizerInput in;
    in.psi_m_rad = x_(0);
    in.theta_m_rad = x_(1);
    in.psi_m_rate_rad_s = x_(2);
    in.theta_m_rate_rad_s = x_(3);
    in.q_m_rad_s = x_(3);
    in.r_m_rad_s = x_(2) * std::cos(x_(1));
    in.r_md_rad_s = r_md_rad_s;
    in.q_md_rad_s = q_md_rad_s;
    return in;
  }

  /// Holds the torque over dt_s.
  void advance(const StabilizerOutput& u, double dt_s) {
    const Eigen::Vector2d du = Eigen::Vector2d(u.tau_a_N_m, u.tau_e_N_m) - model_.tau_trim_N_m;
    const auto f = [&](const Eigen::Vector4d& x) -> Eigen::Vector4d {
      return model_.A_l * x + model_.B_l * du;
    };
    const double h = dt_s / substeps_;
    for (int i = 0; i < substeps_; ++i) {
      const Eigen::Vector4d k1 = f(x_);
      const Eigen::Vector4d k2 = f(x_ + 0.5 * h * k1);
      const Eigen::Vector4d k3 = f(x_ + 0.5 * h * k2);
      const Eigen::Vector4d k4 = f(x_ + h * k3);
      x_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }

  [[nodiscard]] const Eigen::Vector4d& x() const { return x_; }

 private:
  LinearModel model_;
  int substeps_;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
};

/// One closed-loop sample: the sensed state, the command, the state after one period.
struct LoopSample {
  StabilizerInput in;
  StabilizerOutput out;
  Eigen::Vector2d integral_rad;
};

/// Runs `steps` periods from rest with constant inertial rate set-points.
[[nodiscard]] inline std::vector<LoopSample> run_closed_loop(Stabilizer& stab,
                                                             LinearPlantSim& plant, double dt_s,
                                                             int steps, double r_md_rad_s,
                                                             double q_md_rad_s) {
  std::vector<LoopSample> log;
  log.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    LoopSample s;
    s.in = plant.sense(r_md_rad_s, q_md_rad_s);
    s.out = stab.step(s.in);
    s.integral_rad = stab.integral();
    plant.advance(s.out, dt_s);
    log.push_back(s);
  }
  return log;
}

}  // namespace gimbal::ctl::test
