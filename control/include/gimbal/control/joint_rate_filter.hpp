// Joint-rate estimate for the A' x term of eq. (30): backward differences of the encoder
// angles through a first-order low-pass. The paper's encoders have 0.05 deg of white noise per
// reading, so a raw difference at 2 kHz is ~140 deg/s of noise; the low-pass keeps the
// friction compensation (b * rate, a few 0.01 N*m) from turning that noise into torque.
// Pure: no heap, no clock (the sample rate is fixed at construction).
#pragma once

#include <cmath>
#include <numbers>

namespace gimbal::ctl {

inline constexpr double kJointRateCutoff_hz = 20.0;

struct JointRateEstimate {
  double psi_m_rad_s = 0.0;
  double theta_m_rad_s = 0.0;
};

class JointRateFilter {
 public:
  JointRateFilter(double cutoff_hz, double sample_rate_hz)
      : dt_s_(1.0 / sample_rate_hz),
        alpha_(1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz / sample_rate_hz)) {}

  [[nodiscard]] JointRateEstimate step(double psi_m_rad, double theta_m_rad) {
    if (primed_) {
      rate_.psi_m_rad_s += alpha_ * ((psi_m_rad - last_psi_) / dt_s_ - rate_.psi_m_rad_s);
      rate_.theta_m_rad_s += alpha_ * ((theta_m_rad - last_theta_) / dt_s_ - rate_.theta_m_rad_s);
    }
    primed_ = true;
    last_psi_ = psi_m_rad;
    last_theta_ = theta_m_rad;
    return rate_;
  }

 private:
  double dt_s_;
  double alpha_;
  bool primed_ = false;
  double last_psi_ = 0.0;
  double last_theta_ = 0.0;
  JointRateEstimate rate_{};
};

}  // namespace gimbal::ctl
