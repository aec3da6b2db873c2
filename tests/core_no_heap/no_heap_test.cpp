// The portable core allocates nothing at run time: 10 000 cycles of the estimator (propagate
// and update) and of the stabilizer with malloc, calloc, realloc and operator new counted.
// The binary links with -Wl,--wrap for the C allocators (Eigen's aligned_malloc calls malloc)
// and replaces operator new; counting is on only inside the measured window.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/ekf.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
void* __real_malloc(std::size_t n);                 // NOLINT(bugprone-reserved-identifier)
void* __real_calloc(std::size_t n, std::size_t s);  // NOLINT(bugprone-reserved-identifier)
void* __real_realloc(void* p, std::size_t n);       // NOLINT(bugprone-reserved-identifier)
void* __wrap_malloc(std::size_t n) {                // NOLINT(bugprone-reserved-identifier)
  count();
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {  // NOLINT(bugprone-reserved-identifier)
  count();
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {  // NOLINT(bugprone-reserved-identifier)
  count();
  return __real_realloc(p, n);
}
}

// The replacement pair allocates with malloc and frees with free; GCC's mismatch warning does
// not see that new here is malloc.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  count();
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace gimbal {
namespace {

TEST(CoreNoHeap, CountingSeesAnAllocation) {
  // The instrument works: a heap allocation inside the window is counted.
  g_allocations = 0;
  g_counting = true;
  void* volatile p = std::malloc(16);  // volatile: GCC may elide an unused malloc/free pair
  g_counting = false;
  std::free(p);
  EXPECT_EQ(g_allocations.load(), 1);
}

TEST(CoreNoHeap, EstimatorAndStabilizerCyclesAllocateNothing) {
  est::AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(est::EkfConfig{}), est::EkfStatus::kOk);
  est::AttitudeMeasurement z;
  z.joints.theta_m_rad = 0.5;
  ASSERT_EQ(ekf.initialize(z), est::EkfStatus::kOk);
  ctl::Stabilizer stab;
  ASSERT_EQ(
      stab.configure(ctl::StabilizerConfig{}, ctl::linearize_at_paper_point(ctl::GimbalParams{})),
      ctl::StabilizerStatus::kOk);

  g_allocations = 0;
  g_counting = true;
  double sink = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const est::Vec3 inc(1e-5 * (k % 7), -2e-6, 3e-6);
    (void)ekf.propagate({inc, 0.005, 0.5});
    z.roll_rad = 1e-4 * (k % 5);
    const est::UpdateResult r = ekf.update(z);
    const est::Vec3 w = ekf.corrected_rate(inc / 0.005, 0.5);
    ctl::StabilizerInput in;
    in.q_m_rad_s = w.y();
    in.r_m_rad_s = w.z();
    in.theta_m_rad = 0.5;
    const ctl::StabilizerOutput u = stab.step(in);
    sink += r.nis + u.tau_a_N_m;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace gimbal
