// A tuning run: its excitation is the configured one, sample by sample, until it ends; each
// hard limit aborts it with its cause; a request outside the limits is refused before anything
// changes.
#include "gimbal/firmware/tune/tuning_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gimbal::fw {
namespace {

TuneRequest sweep(double amplitude = 0.5, double duration_s = 2.0) {
  return {.axis = TuneAxis::kElevation,
          .kind = ctl::ExcitationKind::kSweep,
          .amplitude_N_m = amplitude,
          .f_start_hz = 2.0,
          .f_end_hz = 200.0,
          .duration_s = duration_s};
}

TuningRun configured(const TuneLimits& limits = {}) {
  TuningRun r;
  EXPECT_TRUE(r.configure(limits, 2000.0));
  return r;
}

TEST(TuningRun, ItAddsTheExcitationSampleBySampleUntilItEnds) {
  TuningRun run = configured();
  ASSERT_EQ(run.start(sweep(), 0.1), TuneRefusal::kNone);
  ctl::Excitation same;
  ASSERT_EQ(same.configure({.kind = ctl::ExcitationKind::kSweep,
                            .amplitude_N_m = 0.5,
                            .f_start_hz = 2.0,
                            .f_end_hz = 200.0,
                            .duration_s = 2.0,
                            .taper_s = 0.5,
                            .sample_rate_hz = 2000.0}),
            ctl::ExcitationStatus::kOk);
  int ticks = 0;
  TuneTick t;
  do {
    t = run.step(0.2, 0.01, 0.1);
    ASSERT_EQ(t.abort, TuneAbort::kNone);
    ASSERT_EQ(t.excitation_N_m, same.next()) << ticks;
    ++ticks;
  } while (!t.done);
  EXPECT_EQ(ticks, 4000);  // 2 s at 2 kHz
  EXPECT_FALSE(run.active());
  EXPECT_EQ(run.step(0.2, 0.01, 0.1).excitation_N_m, 0.0);  // over: nothing more
  EXPECT_EQ(run.runs(), 1U);
  EXPECT_EQ(run.aborts(), 0U);
}

TEST(TuningRun, EachHardLimitAbortsWithItsCause) {
  struct Case {
    double torque, rate, angle;
    TuneAbort cause;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Case cases[] = {
      {9.8, 0.0, 0.1, TuneAbort::kTorque},  // 9.8 + up to 0.5 > 10 once the sweep is up
      {0.0, 1.5, 0.1, TuneAbort::kJointRate},       {0.0, -1.5, 0.1, TuneAbort::kJointRate},
      {0.0, 0.0, 0.1 + 0.1, TuneAbort::kExcursion},  // 5.7 deg from the start
      {nan, 0.0, 0.1, TuneAbort::kTorque},          {0.0, nan, 0.1, TuneAbort::kJointRate},
  };
  for (const Case& c : cases) {
    TuningRun run = configured();
    ASSERT_EQ(run.start(sweep(), 0.1), TuneRefusal::kNone);
    TuneTick t;
    for (int i = 0; i < 4000 && t.abort == TuneAbort::kNone; ++i) {
      t = run.step(c.torque, c.rate, c.angle);
    }
    EXPECT_EQ(t.abort, c.cause) << to_string(c.cause);
    EXPECT_EQ(t.excitation_N_m, 0.0);
    EXPECT_FALSE(run.active());
    EXPECT_EQ(run.aborts(), 1U);
    EXPECT_EQ(run.last_abort(), c.cause);
  }
}

TEST(TuningRun, InsideTheLimitsItRunsToItsEnd) {
  TuningRun run = configured();
  ASSERT_EQ(run.start(sweep(0.5, 2.0), 0.1), TuneRefusal::kNone);
  TuneTick t;
  for (int i = 0; i < 4000; ++i) {
    t = run.step(9.4, 0.99, 0.1 + 0.087);  // 9.4 + 0.5 < 10; 0.99 < 1; 4.98 deg < 5
    ASSERT_EQ(t.abort, TuneAbort::kNone) << i;
  }
  EXPECT_TRUE(t.done);
}

TEST(TuningRun, ARequestOutsideTheLimitsIsRefusedAndChangesNothing) {
  TuningRun run = configured();
  EXPECT_EQ(run.start(sweep(2.5), 0.0), TuneRefusal::kAmplitude);
  EXPECT_EQ(run.start(sweep(0.0), 0.0), TuneRefusal::kAmplitude);
  EXPECT_EQ(run.start(sweep(0.5, 200.0), 0.0), TuneRefusal::kDuration);
  TuneRequest bad_band = sweep();
  bad_band.f_end_hz = 950.0;  // above 0.45 x 2 kHz
  EXPECT_EQ(run.start(bad_band, 0.0), TuneRefusal::kExcitation);
  EXPECT_EQ(run.excitation_status(), ctl::ExcitationStatus::kBadBand);
  EXPECT_FALSE(run.active());
  EXPECT_EQ(run.runs(), 0U);
  ASSERT_EQ(run.start(sweep(), 0.0), TuneRefusal::kNone);
  EXPECT_EQ(run.start(sweep(), 0.0), TuneRefusal::kBusy);
  run.stop();
  EXPECT_FALSE(run.active());
  EXPECT_EQ(run.step(0.0, 0.0, 0.0).excitation_N_m, 0.0);
}

TEST(TuningRun, BadLimitsAreRefusedAndTheOldOnesKept) {
  TuningRun run = configured();
  TuneLimits bad;
  bad.max_torque_N_m = 0.0;
  EXPECT_FALSE(run.configure(bad, 2000.0));
  bad = {};
  bad.taper_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(run.configure(bad, 2000.0));
  EXPECT_FALSE(run.configure({}, 0.0));
  EXPECT_EQ(run.limits().max_torque_N_m, 10.0);
}

TEST(TuningRun, LimitsAboveWhatTheSampleFramesCarryAreRefused) {
  TuningRun run = configured();
  TuneLimits l;
  l.max_amplitude_N_m = kTuneAmplitudeCeiling_N_m;
  l.max_torque_N_m = kTuneTorqueCeiling_N_m;
  l.max_joint_rate_rad_s = kTuneJointRateCeiling_rad_s;
  EXPECT_TRUE(run.configure(l, 2000.0));
  TuneLimits over = l;
  over.max_amplitude_N_m = 2.01;
  EXPECT_FALSE(run.configure(over, 2000.0));
  over = l;
  over.max_torque_N_m = 16.5;
  EXPECT_FALSE(run.configure(over, 2000.0));
  over = l;
  over.max_joint_rate_rad_s = 1.2;
  EXPECT_FALSE(run.configure(over, 2000.0));
  EXPECT_EQ(run.limits().max_torque_N_m, kTuneTorqueCeiling_N_m);
}

}  // namespace
}  // namespace gimbal::fw
