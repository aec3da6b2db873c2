// The portable core allocates nothing at run time: 10 000 cycles of the estimator (propagate
// and update) and of the stabilizer with malloc, calloc, realloc and operator new counted.
// The binary links with -Wl,--wrap for the C allocators (Eigen's aligned_malloc calls malloc)
// and replaces operator new; counting is on only inside the measured window.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "alloc_counter.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/ekf.hpp"

namespace gimbal {
namespace {

TEST(CoreNoHeap, CountingSeesAnAllocation) {
  // The instrument works: a heap allocation inside the window is counted.
  gimbal::testing::start_counting_allocations();
  void* volatile p = std::malloc(16);  // volatile: GCC may elide an unused malloc/free pair
  const long n = gimbal::testing::stop_counting_allocations();
  std::free(p);
  EXPECT_EQ(n, 1);
}

// The paper's six-state estimator and the nine-state one (ins_error_model = kGaussMarkov).
TEST(CoreNoHeap, EstimatorAndStabilizerCyclesAllocateNothing) {
  for (const est::InsErrorModel model :
       {est::InsErrorModel::kWhite, est::InsErrorModel::kGaussMarkov}) {
    est::EkfConfig c;
    c.ins_error_model = model;
    est::AttitudeBiasEkf ekf;
    ASSERT_EQ(ekf.configure(c), est::EkfStatus::kOk);
    est::AttitudeMeasurement z;
    z.joints.theta_m_rad = 0.5;
    ASSERT_EQ(ekf.initialize(z), est::EkfStatus::kOk);
    ctl::Stabilizer stab;
    ASSERT_EQ(
        stab.configure(ctl::StabilizerConfig{}, ctl::linearize_at_paper_point(ctl::GimbalParams{})),
        ctl::StabilizerStatus::kOk);

    gimbal::testing::start_counting_allocations();
    double sink = 0.0;
    for (int k = 0; k < 10000; ++k) {
      const est::Vec3 inc(1e-5 * (k % 7), -2e-6, 3e-6);
      (void)ekf.propagate({inc, 0.005, 0.5});
      z.roll_rad = 1e-4 * (k % 5);
      const est::UpdateResult r = (k % 100 == 0) ? ekf.update_attitude_only(z) : ekf.update(z);
      const est::Vec3 w = ekf.corrected_rate(inc / 0.005, 0.5);
      ctl::StabilizerInput in;
      in.q_m_rad_s = w.y();
      in.r_m_rad_s = w.z();
      in.theta_m_rad = 0.5;
      const ctl::StabilizerOutput u = stab.step(in);
      sink += r.nis + u.tau_a_N_m + (ekf.covariance_healthy() ? 1.0 : 0.0);
    }
    EXPECT_EQ(gimbal::testing::stop_counting_allocations(), 0);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
}  // namespace gimbal
