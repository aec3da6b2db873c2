// PhasePlan: the defaults, the refusals, the swap every round and the first deadline on
// cyclictest's aligned second.
#include "gimbal/tools/rt_latency/phase_plan.hpp"

#include <gtest/gtest.h>

namespace {

using gimbal::tools::rt_latency::PhasePlan;

constexpr std::uint64_t kS = 1'000'000'000;

TEST(PhasePlan, DefaultsAreAQuarterAndThreeQuartersOfThePeriod) {
  const auto plan = PhasePlan::make(500, -1, -1);
  ASSERT_TRUE(plan.has_value()) << plan.error();
  EXPECT_EQ(plan->base().scheduler_us, 125U);
  EXPECT_EQ(plan->base().cyclictest_us, 375U);
  const auto fast = PhasePlan::make(125, -1, -1);  // 8 kHz
  ASSERT_TRUE(fast.has_value()) << fast.error();
  EXPECT_EQ(fast->base().scheduler_us, 31U);
  EXPECT_EQ(fast->base().cyclictest_us, 93U);
}

TEST(PhasePlan, PhasesSwapEveryRound) {
  const auto plan = PhasePlan::make(500, 100, 350);
  ASSERT_TRUE(plan.has_value()) << plan.error();
  EXPECT_EQ(plan->for_round(0).scheduler_us, 100U);
  EXPECT_EQ(plan->for_round(0).cyclictest_us, 350U);
  EXPECT_EQ(plan->for_round(1).scheduler_us, 350U);
  EXPECT_EQ(plan->for_round(1).cyclictest_us, 100U);
  EXPECT_EQ(plan->for_round(2).scheduler_us, 100U);
}

TEST(PhasePlan, FirstDeadlineIsOnePeriodAfterTheAlignedSecondPlusThePhase) {
  const auto plan = PhasePlan::make(500, -1, -1);
  ASSERT_TRUE(plan.has_value()) << plan.error();
  // 41.3 s: the next second is 42 s.
  EXPECT_EQ(plan->first_deadline_ns(0, 41 * kS + 300'000'000), 42 * kS + 625'000U);
  EXPECT_EQ(plan->first_deadline_ns(1, 41 * kS + 300'000'000), 42 * kS + 875'000U);
  // Exactly 0.9 s into a second still takes the next one; past it, the one after (cyclictest).
  EXPECT_EQ(plan->first_deadline_ns(0, 41 * kS + 900'000'000), 42 * kS + 625'000U);
  EXPECT_EQ(plan->first_deadline_ns(0, 41 * kS + 900'000'001), 43 * kS + 625'000U);
}

TEST(PhasePlan, RefusesPeriodsThatDoNotDivideASecond) {
  const auto plan = PhasePlan::make(300, -1, -1);
  ASSERT_FALSE(plan.has_value());
  EXPECT_NE(plan.error().find("does not divide one second"), std::string::npos) << plan.error();
  EXPECT_FALSE(PhasePlan::make(0, -1, -1).has_value());
}

TEST(PhasePlan, RefusesAPhaseNotBelowThePeriod) {
  const auto plan = PhasePlan::make(500, 500, 100);
  ASSERT_FALSE(plan.has_value());
  EXPECT_NE(plan.error().find("not below the period"), std::string::npos) << plan.error();
  EXPECT_FALSE(PhasePlan::make(500, 100, 700).has_value());
}

TEST(PhasePlan, RefusesEqualPhases) {
  const auto plan = PhasePlan::make(500, 200, 200);
  ASSERT_FALSE(plan.has_value());
  EXPECT_NE(plan.error().find("wake together"), std::string::npos) << plan.error();
}

}  // namespace
