// Guidance allocates nothing at run time: 10 000 steps in each mode, earth-fixed and inertial,
// with malloc, calloc, realloc and operator new counted (the pattern of tests/core_no_heap).
// The binary links with -Wl,--wrap for the C allocators (Eigen's aligned_malloc calls malloc)
// and replaces operator new; counting is on only inside the measured window.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "alloc_counter.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"

namespace gimbal::fw {
namespace {

TEST(GuidanceNoHeap, NoAllocationInAnyMode) {
  Guidance g;
  GuidanceConfig c;
  c.latitude_rad = 0.7;
  ASSERT_EQ(g.configure(c), GuidanceStatus::kOk);
  GuidanceInput in;
  in.dt_s = 5e-4;
  in.attitude_valid = true;
  in.ins_rates_valid = true;
  in.w_b_0_b_rad_s = est::Vec3(0.01, -0.02, 0.03);
  in.slew_q_rad_s = 0.3;
  in.cage_psi_m_rad = 0.2;
  double sum = 0.0;
  gimbal::testing::start_counting_allocations();
  for (int k = 0; k < 40000; ++k) {
    in.time_s = 5e-4 * k;
    in.mode = static_cast<GuidanceMode>((k / 10000) % 4);
    in.earth_fixed = (k / 500) % 2 == 0;
    in.C_n_m_hat = est::R3(1e-4 * k) * est::R2(-2e-5 * k);
    const RateSetpoint sp = g.step(in);
    sum += sp.q_md_rad_s + sp.r_md_rad_s;
  }
  EXPECT_EQ(gimbal::testing::stop_counting_allocations(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_NE(sum, 0.0);  // the steps did compute something
}

}  // namespace
}  // namespace gimbal::fw
