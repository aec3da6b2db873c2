// No heap after start-up: the running firmware's tasks allocate
// nothing over 40 000 ticks (20 s at 2 kHz: 40 000 inner, 4 000 estimator, 1 000 telemetry and
// 200 health runs), through ALIGN, STABILIZE, HOLD, SLEW and CAGE, with commands, an INS
// silence and its return. Allocations are counted only while the firmware runs: the counting
// window closes around the simulated world's advance (the board is host code).
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "firmware_fixture.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;

/// Stops counting while the world advances, counts while the firmware's tasks run.
class CountingWaiter final : public hal::TickWaiter {
 public:
  explicit CountingWaiter(hal::TickWaiter& inner) : inner_(inner) {}
  long allocations = 0;
  bool armed = false;

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override {
    if (armed) {
      allocations += gimbal::testing::stop_counting_allocations();
    }
    auto r = inner_.wait_until(deadline_ns);
    if (armed) {
      gimbal::testing::start_counting_allocations();
    }
    return r;
  }
  [[nodiscard]] std::uint64_t DoMinPeriodNs() const override { return inner_.min_period_ns(); }
  hal::TickWaiter& inner_;
};

TEST(FirmwareNoHeap, CountingSeesAnAllocation) {
  gimbal::testing::start_counting_allocations();
  void* volatile p = std::malloc(16);  // volatile: GCC may elide an unused malloc/free pair
  const long n = gimbal::testing::stop_counting_allocations();
  std::free(p);
  EXPECT_EQ(n, 1);
}

TEST(FirmwareNoHeap, EveryTaskOfTheRunningFirmwareAllocatesNothing) {
  testing::FirmwareOnBoard f;
  CountingWaiter waiter(*f.waiter);
  auto tick = [&] {
    ASSERT_TRUE(f.firmware->scheduler().run_once(waiter, f.board->clock()).has_value());
    if (!f.board->started() && f.board->torque().enabled()) {
      f.board->start_scenario(f.board->clock().time_ns());
    }
  };
  // Start-up (drivers built, BOOT) is allowed to allocate nothing either, but is not counted.
  for (int i = 0; i < 200 && f.firmware->mode() != Mode::kStabilize; ++i) {
    tick();
  }
  ASSERT_EQ(f.firmware->mode(), Mode::kStabilize);

  // Host commands are queued outside the window (the host node is host code).
  auto command = [&](Mode m, bool hold, double slew_r) {
    waiter.armed = false;
    (void)gimbal::testing::stop_counting_allocations();
    can::CmdMode c;
    c.mode_req = static_cast<std::uint32_t>(m);
    c.hold = hold;
    c.slew_r_rad_s = slew_r;
    f.send_from_host(c);
    waiter.armed = true;
    gimbal::testing::start_counting_allocations();
  };
  waiter.armed = true;
  gimbal::testing::start_counting_allocations();
  std::uint64_t ticks = 0;
  for (int phase = 0; phase < 8; ++phase) {
    for (int i = 0; i < 5000; ++i, ++ticks) {
      if (i % 100 == 0) {
        switch (phase) {
          case 1:
            command(Mode::kStabilize, true, 0.0);
            break;  // HOLD
          case 2:
            command(Mode::kSlew, false, 0.05);
            break;  // SLEW
          case 3:
            command(Mode::kCage, false, 0.0);
            break;  // CAGE
          case 4:
            command(Mode::kStabilize, false, 0.0);
            break;  // back
          default:
            break;
        }
      }
      if (phase == 5 && i == 0) {
        f.board->set_ins_silent(true);
      }
      if (phase == 6 && i == 0) {
        f.board->set_ins_silent(false);
      }
      tick();
    }
  }
  waiter.armed = false;
  const long n = waiter.allocations + gimbal::testing::stop_counting_allocations();
  EXPECT_EQ(n, 0);
  EXPECT_EQ(ticks, 40000U);
  const FirmwareCounters& c = f.firmware->counters();
  EXPECT_GE(c.estimator_runs, 4000U);
  EXPECT_GE(c.telemetry_runs, 1000U);
  EXPECT_GE(c.health_runs, 200U);
  EXPECT_GE(f.firmware->modes().entries(Mode::kSlew), 1U);
  EXPECT_GE(f.firmware->modes().entries(Mode::kCage), 1U);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

}  // namespace
}  // namespace gimbal::fw
