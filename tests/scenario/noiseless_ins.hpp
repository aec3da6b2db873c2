// An INS without errors at 100 Hz, for the INS model tests (sensors_test.cpp,
// ins_real_errors_test.cpp): each test turns on the one error it checks.
#pragma once

#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim::test {

inline InsConfig noiseless_ins() {
  InsConfig c;
  c.rate_hz = 100.0;  // the timing tests count on a 10 ms period
  c.euler_sigma_rad.setZero();
  c.rate_fixed_bias_rad_s.setZero();
  c.rate_bias_instability_rad_s = 0.0;
  c.rate_arw_rad_sqrt_s = 0.0;
  return c;
}

}  // namespace gimbal::sim::test
