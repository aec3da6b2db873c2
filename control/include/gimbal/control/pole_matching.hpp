// Discrete PI gains for the dynamically inverted joint (Section 5) at a finite sample rate.
//
// After the inversion (30) each joint rate y integrates the commanded acceleration, held over
// one period T (zero-order hold): y[k+1] = y[k] + T ydd_c[k]. The discrete PI is
//   I[k] = I[k-1] + T e[k],   ydd_c[k] = kp_d e[k] + ki_d I[k]          (backward-Euler sum)
// and the closed loop from the rate set-point has the characteristic polynomial
//   z^2 + (T kp_d + T^2 ki_d - 2) z + (1 - T kp_d).
// Pole matching puts its roots at z_i = exp(s_i T), s_i the roots of s^2 + 2 xi wn s + wn^2:
//   a1 = -(z_1 + z_2), a0 = z_1 z_2 = exp(-2 xi wn T)
//   kp_d = (1 - a0) / T,   ki_d = (1 + a1 + a0) / T^2.
// As wn T -> 0 these tend to the continuous gains 2 xi wn and wn^2. At wn T = 0.314 (100 Hz at
// 2 kHz) kp_d = 0.786 kp and ki_d = 0.780 ki; the naive kp_d = kp, ki_d = ki would instead
// place the poles at 118.6 Hz with xi = 0.94.
//
// Only the poles are matched: the loop zero z0 = kp_d / (kp_d + T ki_d) sits at 0.837, where
// exp(-wn T / (2 xi)) = 0.822 maps the continuous zero, so a set-point step overshoots by 23 %
// instead of the continuous 18 % at 2 kHz (19 % at 50 Hz and 4 kHz). The disturbance response
// of the stabilization is set by the poles.
#pragma once

namespace gimbal::ctl {

struct DiscretePiGains {
  double kp_1_s = 0.0;   ///< kp_d, rad/s^2 of command per rad/s of rate error
  double ki_1_s2 = 0.0;  ///< ki_d, rad/s^2 of command per rad of integrated rate error
};

/// Pole-matched gains for wn_rad_s > 0, xi > 0 and period dt_s > 0 (the caller validates;
/// any xi > 0 works: complex, double or real poles).
[[nodiscard]] DiscretePiGains pole_matched_pi_gains(double wn_rad_s, double xi, double dt_s);

}  // namespace gimbal::ctl
