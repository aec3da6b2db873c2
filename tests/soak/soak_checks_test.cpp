// The soak's checker on made-up ticks, continued: counters, lateness and telemetry.
#include <gtest/gtest.h>

#include <string>

#include "soak_invariants.hpp"
#include "soak_ticks.hpp"

namespace gimbal::soak {
namespace {

using test::Ticks;

TEST(SoakInvariants, ACounterThatGoesBackIsReportedWithItsName) {
  Ticks t;
  t.next([](TickObservation& o) { o.counters[1].value = 5; });
  t.next([](TickObservation& o) { o.counters[1].value = 4; });
  EXPECT_EQ(t.first(), "counter b went back from 5 to 4");
}

TEST(SoakInvariants, LatenessAboveTheInjectedStallIsAViolation) {
  Ticks t;
  t.next([](TickObservation& o) {
    o.stall_ns = 1000;
    o.lateness_ns = 1000;
  });
  EXPECT_EQ(t.checker.violation_count(), 0U);
  t.next([](TickObservation& o) {
    o.stall_ns = 0;
    o.lateness_ns = 1;
  });
  EXPECT_NE(t.first().find("woke 1 ns late with a CPU stall of 0 ns"), std::string::npos);
}

TEST(SoakInvariants, TelemetryMustPassItsChecksAndTellTheFirmwaresState) {
  Ticks refused;
  refused.next([](TickObservation& o) {
    o.telemetry.refused = 2;
    o.telemetry.refused_why = "bad CRC";
  });
  EXPECT_NE(refused.first().find("2 telemetry frames refused by the host (bad CRC)"),
            std::string::npos);
  Ticks status;
  status.next([](TickObservation& o) {
    o.telemetry.status = true;
    o.telemetry.mode = static_cast<std::uint32_t>(fw::Mode::kAlign);
    o.telemetry.aligned = true;
  });
  EXPECT_NE(status.first().find("telemetry says mode 1"), std::string::npos);
  Ticks joints;
  joints.next([](TickObservation& o) {
    o.telemetry.status = o.telemetry.joints = o.telemetry.aligned = true;
    o.telemetry.mode = static_cast<std::uint32_t>(fw::Mode::kStabilize);
    o.telemetry.joint_error_counts = 2.5;
  });
  EXPECT_NE(joints.first().find("telemetry joint angle 2.5 counts"), std::string::npos);
  Ticks uptime;
  auto status_at = [](std::uint32_t s) {
    return [s](TickObservation& o) {
      o.telemetry.status = o.telemetry.aligned = true;
      o.telemetry.mode = static_cast<std::uint32_t>(fw::Mode::kStabilize);
      o.telemetry.uptime_s = s;
    };
  };
  uptime.next(status_at(7));
  uptime.next(status_at(6));
  EXPECT_NE(uptime.first().find("went back"), std::string::npos);
  Ticks counts;  // GMB_TlmFaults carries the low bytes of the firmware's totals
  counts.next([](TickObservation& o) { o.fault_totals[4] = 300; });
  counts.next([](TickObservation& o) {
    o.fault_totals[4] = 302;  // the telemetry went out between 300 and 302
    o.telemetry.faults = true;
    o.telemetry.fault_counts[4] = 301 & 0xFF;
  });
  EXPECT_EQ(counts.checker.violation_count(), 0U) << counts.first();
  counts.next([](TickObservation& o) { o.telemetry.fault_counts[4] = 40; });
  EXPECT_NE(counts.first().find("telemetry OverrunCount is 40, the firmware's total was 302"),
            std::string::npos)
      << counts.first();
}

}  // namespace
}  // namespace gimbal::soak
