// Pole-matched discrete PI gains; see pole_matching.hpp.
#include "gimbal/control/pole_matching.hpp"

#include <cmath>

namespace gimbal::ctl {

DiscretePiGains pole_matched_pi_gains(double wn_rad_s, double xi, double dt_s) {
  const double sigma = xi * wn_rad_s * dt_s;  // -Re(s) T
  const double decay = std::exp(-sigma);
  double sum_z = 0.0;  // z_1 + z_2
  if (xi < 1.0) {
    const double wd_T = wn_rad_s * dt_s * std::sqrt(1.0 - xi * xi);
    sum_z = 2.0 * decay * std::cos(wd_T);
  } else {
    const double spread_T = wn_rad_s * dt_s * std::sqrt(xi * xi - 1.0);
    sum_z = 2.0 * decay * std::cosh(spread_T);
  }
  const double a1 = -sum_z;
  const double a0 = decay * decay;
  DiscretePiGains g;
  g.kp_1_s = (1.0 - a0) / dt_s;
  g.ki_1_s2 = (1.0 + a1 + a0) / (dt_s * dt_s);
  return g;
}

}  // namespace gimbal::ctl
