// The soak's checker on made-up ticks: each invariant holds on a clean run and fails when its
// rule is broken (the soak's own assertions, shown to fail).
#include "soak_invariants.hpp"

#include <gtest/gtest.h>

#include <string>

#include "soak_ticks.hpp"

namespace gimbal::soak {
namespace {

using test::Ticks;

TEST(SoakInvariants, CleanTicksKeepEveryInvariant) {
  Ticks t;
  t.run(1000);
  EXPECT_EQ(t.checker.violation_count(), 0U);
  EXPECT_EQ(t.checker.stats().ticks, 1000U);
}

TEST(SoakInvariants, ANonFiniteStateIsReportedOnceWhileItLasts) {
  Ticks t;
  for (int i = 0; i < 10; ++i) {
    t.next([](TickObservation& o) { o.non_finite = "estimator bias"; });
  }
  t.next([](TickObservation& o) { o.non_finite = nullptr; });
  t.next([](TickObservation& o) { o.non_finite = "inner torque"; });
  EXPECT_EQ(t.checker.violation_count(), 2U);
  EXPECT_NE(t.first().find("non-finite estimator bias"), std::string::npos);
}

TEST(SoakInvariants, JointAnglesOffTheTruthCountOnlyWhileAlignedWithValidEncoders) {
  Ticks t;
  t.next([](TickObservation& o) { o.joint_error_counts = 0.9; });
  t.next([](TickObservation& o) {
    o.joint_error_counts = 40.0;
    o.aligned = false;
  });
  t.next([](TickObservation& o) {
    o.aligned = true;
    o.encoders_valid = false;
  });
  EXPECT_EQ(t.checker.violation_count(), 0U);
  t.next([](TickObservation& o) { o.encoders_valid = true; });
  EXPECT_EQ(t.checker.violation_count(), 1U);
  EXPECT_NE(t.first().find("40.0 counts from the truth"), std::string::npos);
}

TEST(SoakInvariants, TenBadDtgFramesNeedSafeAtOnce) {
  Ticks late;
  for (std::uint32_t k = 1; k <= 12; ++k) {
    late.next([k](TickObservation& o) { o.dtg_bad_run = k; });
  }
  late.run(3);
  EXPECT_EQ(late.checker.violation_count(), 1U);
  EXPECT_NE(late.first().find("no SAFE by the same tick after 10 bad DTG frames"),
            std::string::npos)
      << late.first();
  Ticks on_time;
  for (std::uint32_t k = 1; k <= 10; ++k) {
    on_time.next([k](TickObservation& o) {
      o.dtg_bad_run = k;
      if (k == 10) {
        o.mode = fw::Mode::kSafe;
        o.fatal = FatalCause::kDtg;
      }
    });
  }
  on_time.run(10);
  EXPECT_EQ(on_time.checker.violation_count(), 0U);
  EXPECT_EQ(on_time.checker.stats().safe_entries, 1U);
  EXPECT_EQ(on_time.checker.stats().fatal_conditions, 1U);
}

TEST(SoakInvariants, SafeForTheDtgAfterFiveBadFramesIsAViolation) {
  Ticks t;
  for (std::uint32_t k = 1; k <= 5; ++k) {
    t.next([k](TickObservation& o) { o.dtg_bad_run = k; });
  }
  t.run(10);
  t.next([](TickObservation& o) {
    o.dtg_bad_run = 0;
    o.mode = fw::Mode::kSafe;
    o.fatal = FatalCause::kDtg;
  });
  EXPECT_EQ(t.checker.violation_count(), 1U);
  EXPECT_NE(t.first().find("SAFE for the DTG without its documented condition"), std::string::npos);
  EXPECT_NE(t.first().find("longest run since the last SAFE 5"), std::string::npos);
}

TEST(SoakInvariants, AStormLosesTheCountAndNeedsSafeAtItsTick) {
  Ticks t;
  t.next([](TickObservation& o) {
    o.storm_run = 1;
    o.encoder_storm = true;
  });
  EXPECT_NE(t.first().find("no SAFE by the same tick after an encoder storm"), std::string::npos)
      << t.first();
  Ticks safe;
  safe.next([](TickObservation& o) {
    o.storm_run = 1;
    o.encoder_storm = true;
    o.mode = fw::Mode::kSafe;
    o.fatal = FatalCause::kEncoder;
  });
  safe.run(30);
  EXPECT_EQ(safe.checker.violation_count(), 0U) << safe.first();
}

TEST(SoakInvariants, TenOverrunsNeedSafeAtTheNextTickAndALongStallAtItsOwn) {
  auto stalled = [](Ticks& t, int n, std::uint64_t ns) {
    for (int i = 0; i < n; ++i) {
      t.next([ns](TickObservation& o) { o.stall_ns = o.lateness_ns = ns; });
    }
  };
  auto clean = [](TickObservation& o) { o.stall_ns = o.lateness_ns = 0; };
  auto safe = [](TickObservation& o) {
    o.stall_ns = o.lateness_ns = 0;
    o.mode = fw::Mode::kSafe;
    o.fatal = FatalCause::kOverrun;
  };
  Ticks in_time;
  stalled(in_time, 10, 800'000);
  in_time.next(safe);
  EXPECT_EQ(in_time.checker.violation_count(), 0U) << in_time.first();
  Ticks late;
  stalled(late, 10, 800'000);
  late.next(clean);
  late.next(safe);
  EXPECT_NE(late.first().find("no SAFE by the next tick after 10 overrunning ticks"),
            std::string::npos)
      << late.first();
  Ticks nine;  // one short of the run: no SAFE owed, and one would be a violation
  stalled(nine, 9, 800'000);
  nine.next(clean);
  nine.run(250);
  EXPECT_EQ(nine.checker.violation_count(), 0U);
  nine.next(safe);
  EXPECT_NE(nine.first().find("SAFE for the loop's overruns without its documented condition"),
            std::string::npos)
      << nine.first();
  Ticks freeze;  // 120 ms: past the 100-ms lateness limit
  stalled(freeze, 1, 120'000'000);
  EXPECT_NE(freeze.first().find("no SAFE by the same tick after a tick woken 120.0 ms late"),
            std::string::npos)
      << freeze.first();
}

TEST(SoakInvariants, SafeWithoutAFatalCauseIsAViolationUnlessTheBootTimedOut) {
  Ticks t;
  t.run(1);
  t.next([](TickObservation& o) { o.mode = fw::Mode::kSafe; });
  EXPECT_NE(t.first().find("SAFE without a documented fatal condition"), std::string::npos);
  Ticks boot;
  boot.o.mode = fw::Mode::kBoot;
  boot.o.aligned = false;
  boot.run(20'001);  // 10 s and a tick in BOOT
  boot.next([](TickObservation& o) {
    o.mode = fw::Mode::kSafe;
    o.boot_timeout = true;
  });
  EXPECT_EQ(boot.checker.violation_count(), 0U) << boot.first();
}

TEST(SoakInvariants, AnAlignWithTheCauseGoneMustReachStabilize) {
  auto safe = [](Ticks& t) {
    t.next([](TickObservation& o) {
      o.mode = fw::Mode::kSafe;
      o.fatal = FatalCause::kDtg;
      o.dtg_bad_run = 10;
    });
    t.next([](TickObservation& o) {
      o.dtg_bad_run = 0;
      o.quiet = true;
      o.align_commanded = true;
    });
  };
  Ticks ok;
  ok.o.dtg_bad_run = 9;
  safe(ok);
  ok.next([](TickObservation& o) {
    o.mode = fw::Mode::kBoot;
    o.fatal = FatalCause::kNone;
  });
  ok.run(100);
  ok.next([](TickObservation& o) { o.mode = fw::Mode::kStabilize; });
  ok.run(2000);
  EXPECT_EQ(ok.checker.violation_count(), 0U) << ok.first();
  EXPECT_EQ(ok.checker.stats().recoveries, 1U);
  Ticks stuck;
  stuck.o.dtg_bad_run = 9;
  safe(stuck);
  stuck.run(1100);
  EXPECT_NE(stuck.first().find("no STABILIZE within 500 ms of ModeReq = Align"), std::string::npos)
      << stuck.first();
  Ticks lost;  // a count lost for good (no index on the board): nothing owed
  lost.o.dtg_bad_run = 9;
  lost.o.encoders_referenced = false;
  safe(lost);
  lost.run(1100);
  EXPECT_EQ(lost.checker.violation_count(), 0U) << lost.first();
  EXPECT_EQ(lost.checker.stats().unrecoverable_aligns, 1U);
  Ticks new_fault;  // a fault starts before the deadline: nothing owed
  new_fault.o.dtg_bad_run = 9;
  safe(new_fault);
  new_fault.run(100);
  new_fault.next([](TickObservation& o) { o.quiet = false; });
  new_fault.run(1100);
  EXPECT_EQ(new_fault.checker.violation_count(), 0U) << new_fault.first();
}

}  // namespace
}  // namespace gimbal::soak
