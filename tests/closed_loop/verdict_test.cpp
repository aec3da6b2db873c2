// judge(): the verdict's rules on summaries made by hand (the whole run: the gimbal_sim_verdict
// test on the example).
#include "gimbal/closed_loop/verdict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gimbal::sim::closed_loop {
namespace {

RunSummary healthy() {
  RunSummary s;
  s.updates_accepted = 24000;
  s.updates_rejected = 0;
  s.attitude_error_max_deg = 0.4;
  s.elevation_max_abs_deg = 10.0;
  return s;
}

TEST(Verdict, AConvergedRunPasses) {
  const RunVerdict v = judge(healthy(), sim::VerdictLimits{});
  EXPECT_FALSE(v.failed);
  EXPECT_FALSE(v.diverged);
  EXPECT_FALSE(v.gimbal_lock);
  EXPECT_TRUE(v.reasons.empty());
  EXPECT_TRUE(verdict_json(v)["ok"].get<bool>());
}

TEST(Verdict, MostlyRejectedUpdatesAreADivergence) {
  RunSummary s = healthy();
  s.updates_accepted = 10737;
  s.updates_rejected = 13263;  // the 55 %
  const RunVerdict v = judge(s, sim::VerdictLimits{});
  EXPECT_TRUE(v.diverged);
  EXPECT_TRUE(v.failed);
  EXPECT_NEAR(v.rejected_fraction, 0.5526, 1e-4);
  ASSERT_EQ(v.reasons.size(), 1U);
  EXPECT_NE(v.reasons[0].find("55.3 %"), std::string::npos) << v.reasons[0];
  // At the limit itself: not yet.
  s.updates_accepted = 80;
  s.updates_rejected = 20;
  EXPECT_FALSE(judge(s, sim::VerdictLimits{}).diverged);
  // No update at all is no evidence of a divergence.
  s.updates_accepted = 0;
  s.updates_rejected = 0;
  EXPECT_FALSE(judge(s, sim::VerdictLimits{}).diverged);
}

TEST(Verdict, ALargeOrNonFiniteAttitudeErrorIsADivergence) {
  RunSummary s = healthy();
  s.attitude_error_max_deg = 10.5;
  EXPECT_TRUE(judge(s, sim::VerdictLimits{}).diverged);
  s.attitude_error_max_deg = std::nan("");
  EXPECT_TRUE(judge(s, sim::VerdictLimits{}).diverged);
  sim::VerdictLimits loose;
  loose.max_attitude_error_rad = 20.0 * est::units::kDeg;
  s.attitude_error_max_deg = 10.5;
  EXPECT_FALSE(judge(s, loose).diverged);
}

TEST(Verdict, TheElevationJointAt90DegreesIsFlaggedAndFailsUnlessAllowed) {
  RunSummary s = healthy();
  s.gimbal_lock_s = 74.691;
  s.elevation_max_abs_deg = 92.2;
  const RunVerdict v = judge(s, sim::VerdictLimits{});
  EXPECT_TRUE(v.gimbal_lock);
  EXPECT_FALSE(v.diverged);
  EXPECT_TRUE(v.failed);
  ASSERT_EQ(v.reasons.size(), 1U);
  EXPECT_NE(v.reasons[0].find("74.691 s"), std::string::npos) << v.reasons[0];
  sim::VerdictLimits allowed;
  allowed.fail_on_gimbal_lock = false;
  const RunVerdict w = judge(s, allowed);
  EXPECT_TRUE(w.gimbal_lock);
  EXPECT_FALSE(w.failed);
  EXPECT_EQ(w.reasons.size(), 1U);  // still reported
}

TEST(Verdict, TheModeCountsItsRuns) {
  RunSummary bad = healthy();
  bad.attitude_error_max_deg = 100.0;
  const std::vector<RunVerdict> v{judge(healthy(), {}), judge(bad, {}), judge(healthy(), {})};
  const nlohmann::json j = verdicts_json(v, {});
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["runs"].get<int>(), 3);
  EXPECT_EQ(j["failed"].get<int>(), 1);
  EXPECT_EQ(j["diverged"].get<int>(), 1);
  EXPECT_EQ(j["gimbal_lock"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(j["limits"]["max_attitude_error_deg"].get<double>(), 10.0);
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
