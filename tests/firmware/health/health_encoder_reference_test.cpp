// The encoders' reference and the loop's stall verdict in the health monitor: a count that may
// be off is flagged (no alignment on it), one off by more than the limit or unknown is fatal
// until a reference restores it; both are judged only once the encoders were valid.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gimbal/firmware/health/health_monitor.hpp"
#include "health_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::good_inner;
using test::kMs;

InnerHealthSample uncertain(std::uint64_t now_ns, double uncertainty_rad) {
  InnerHealthSample s = good_inner(now_ns);
  s.encoders_referenced = false;
  s.encoder_uncertainty_rad = uncertainty_rad;
  return s;
}

TEST(HealthEncoderReference, ASmallUncertaintyIsFlaggedNotFatal) {
  HealthMonitor h;
  h.on_inner(good_inner(1 * kMs));
  h.on_inner(uncertain(2 * kMs, 1e-4));
  EXPECT_TRUE(h.flags().encoder_unreferenced);
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_EQ(h.counters().encoder_unreferenced_events, 1U);
  h.on_inner(uncertain(3 * kMs, 1e-4));
  EXPECT_EQ(h.counters().encoder_unreferenced_events, 1U);  // one episode
}

TEST(HealthEncoderReference, AboveTheLimitOrUnknownIsFatalUntilReferencedAgain) {
  const double limit = HealthConfig{}.encoder_fatal_uncertainty_rad;
  for (const double u : {2.0 * limit, std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()}) {
    HealthMonitor h;
    h.on_inner(good_inner(1 * kMs));
    h.on_inner(uncertain(2 * kMs, u));
    EXPECT_TRUE(h.reactions().fatal) << u;
    EXPECT_STREQ(h.reactions().fatal_reason, kFatalEncoderReference) << u;
    EXPECT_EQ(h.counters().encoder_reference_fatal_events, 1U) << u;
    h.acknowledge_fatal();
    EXPECT_TRUE(h.reactions().fatal) << u << ": the count is still unknown";
    h.on_inner(good_inner(3 * kMs));  // an index confirmed the count
    h.acknowledge_fatal();
    EXPECT_FALSE(h.reactions().fatal) << u;
  }
}

TEST(HealthEncoderReference, AtTheLimitIsNotFatal) {
  HealthMonitor h;
  h.on_inner(good_inner(1 * kMs));
  h.on_inner(uncertain(2 * kMs, HealthConfig{}.encoder_fatal_uncertainty_rad));
  EXPECT_FALSE(h.reactions().fatal);
}

TEST(HealthEncoderReference, NotJudgedBeforeTheEncodersWereValid) {
  HealthMonitor h;
  InnerHealthSample s = uncertain(1 * kMs, std::numeric_limits<double>::infinity());
  s.encoders_valid = false;  // an encoder with an index, waiting for it in ALIGN
  h.on_inner(s);
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_FALSE(h.flags().encoder_unreferenced);
}

TEST(HealthEncoderReference, ALimitThatIsNotPositiveAndFiniteIsRefused) {
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    HealthConfig c;
    c.encoder_fatal_uncertainty_rad = bad;
    HealthMonitor h;
    EXPECT_FALSE(h.configure(c)) << bad;
  }
}

}  // namespace
}  // namespace gimbal::fw
