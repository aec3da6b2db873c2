// FaultInjector on a SimBoard, without the firmware: each event reaches its device at the first
// tick at or after its time, windows open and close, repeats run their ticks, and a schedule
// the board cannot apply is refused with the event named.
#include "gimbal/lockstep/fault_injector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/receiver.hpp"

namespace gimbal::sim::lockstep {
namespace {

using sim::FaultEvent;
using sim::FaultKind;

constexpr double kT = 0.0005;  // 2 kHz

std::unique_ptr<SimBoard> started_board(SimBoard::Can can = SimBoard::Can::kSimulated) {
  auto b = SimBoard::create(sim::default_config(), can);
  EXPECT_TRUE(b.has_value()) << b.error();
  (*b)->start_scenario(0);
  return std::move(*b);
}

sim::FaultSchedule one(FaultEvent e) { return sim::FaultSchedule{{e}}; }

TEST(FaultInjector, CountedDtgAndEncoderFaultsReachTheirDevicesAtTheirTime) {
  auto board = started_board();
  sim::FaultSchedule s;
  s.events.push_back({.time_s = 0.01, .kind = FaultKind::kDtgCrc, .count = 3});
  s.events.push_back({.time_s = 0.01, .kind = FaultKind::kDtgDrop, .count = 2});
  s.events.push_back({.time_s = 0.02,
                      .kind = FaultKind::kEncoderLostEdges,
                      .count = 5,
                      .joint = sim::FaultJoint::kAzimuth});
  s.events.push_back({.time_s = 0.02,
                      .kind = FaultKind::kEncoderIllegal,
                      .count = 2,
                      .joint = sim::FaultJoint::kBase});
  auto inj = FaultInjector::create(*board, s);
  ASSERT_TRUE(inj.has_value()) << inj.error();
  ASSERT_TRUE(inj->before_tick(0.0095).has_value());
  EXPECT_EQ(board->dtg_spi().pending_injections(), 0);
  EXPECT_DOUBLE_EQ(inj->next_event_s(), 0.01);
  ASSERT_TRUE(inj->before_tick(0.01).has_value());
  EXPECT_EQ(board->dtg_spi().pending_injections(), 5);
  EXPECT_EQ(board->encoder_edges().pending_faults(), 0U);
  ASSERT_TRUE(inj->before_tick(0.0205).has_value());  // a tick after 0.02: applied then
  EXPECT_EQ(board->encoder_edges().pending_faults(), 7U);
  EXPECT_EQ(inj->applied()[static_cast<std::size_t>(FaultKind::kDtgCrc)], 1U);
  EXPECT_EQ(inj->applied_total(), 4U);
  EXPECT_TRUE(std::isinf(inj->next_event_s()));
}

TEST(FaultInjector, WindowsOpenAtTheirTimeAndCloseAtTheirEnd) {
  auto board = started_board();
  auto inj = FaultInjector::create(
      *board, one({.time_s = 0.1, .kind = FaultKind::kDtgStuck, .duration_s = 0.002}));
  ASSERT_TRUE(inj.has_value());
  ASSERT_TRUE(inj->before_tick(0.0995).has_value());
  EXPECT_EQ(board->dtg_spi().pending_injections(), 0);
  EXPECT_FALSE(inj->active());
  for (int k = 0; k < 4; ++k) {  // 0.1000, 0.1005, 0.1010, 0.1015: stuck
    ASSERT_TRUE(inj->before_tick(0.1 + k * kT).has_value());
    EXPECT_EQ(board->dtg_spi().pending_injections(), 1) << k;
    EXPECT_TRUE(inj->active());
  }
  ASSERT_TRUE(inj->before_tick(0.102).has_value());
  EXPECT_EQ(board->dtg_spi().pending_injections(), 0);
  EXPECT_FALSE(inj->active());
  EXPECT_DOUBLE_EQ(inj->last_activity_s(), 0.1015);
}

TEST(FaultInjector, CpuStallsRepeatForTheirTicksThroughTheBoardsCpu) {
  auto board = started_board();
  auto inj = FaultInjector::create(
      *board, one({.time_s = 0.05, .kind = FaultKind::kCpuStall, .count = 3, .stall_s = 0.002}));
  ASSERT_TRUE(inj.has_value());
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(inj->before_tick(0.05 + k * 0.0025).has_value());
    EXPECT_EQ(board->cpu().take_stall(), 2'000'000U) << k;
  }
  ASSERT_TRUE(inj->before_tick(0.06).has_value());
  EXPECT_EQ(board->cpu().take_stall(), 0U);
  EXPECT_FALSE(inj->active());
}

TEST(FaultInjector, AGivenStallFunctionReplacesTheBoardsCpu) {
  auto board = started_board();
  std::uint64_t stalled = 0;
  auto inj = FaultInjector::create(
      *board, one({.time_s = 0.0, .kind = FaultKind::kCpuStall, .stall_s = 0.003}),
      [&stalled](std::uint64_t ns) { stalled += ns; });
  ASSERT_TRUE(inj.has_value());
  ASSERT_TRUE(inj->before_tick(0.0005).has_value());
  EXPECT_EQ(stalled, 3'000'000U);
  EXPECT_EQ(board->cpu().pending_ns(), 0U);
}

TEST(FaultInjector, CanRulesFloodsAndBusOffReachTheWire) {
  auto board = started_board();
  sim::FaultSchedule s;
  s.events.push_back({.time_s = 0.0, .kind = FaultKind::kCanDrop, .count = 100, .can_id = 0x100});
  s.events.push_back({.time_s = 0.0, .kind = FaultKind::kCanDelay, .can_id = 0x101});
  s.events.push_back(
      {.time_s = 0.0, .kind = FaultKind::kCanFlood, .duration_s = 0.01, .rate_hz = 1000.0});
  s.events.push_back({.time_s = 0.0, .kind = FaultKind::kCanBusOff, .duration_s = 0.2});
  auto inj = FaultInjector::create(*board, s);
  ASSERT_TRUE(inj.has_value());
  ASSERT_TRUE(inj->before_tick(0.0005).has_value());
  EXPECT_EQ(board->wire().pending_rules(), 2U);
  EXPECT_EQ(board->wire().floods_active(), 1U);
  EXPECT_EQ(board->gimbal_can().state(), hal::BusState::kBusOff);
  ASSERT_TRUE(board->gimbal_can().recover().has_value());
  board->advance_to(100'000'000);
  EXPECT_FALSE(board->gimbal_can().send(hal::CanFrame{.id = 0x300, .dlc = 8}).has_value());
  board->advance_to(200'000'000);
  ASSERT_TRUE(board->gimbal_can().recover().has_value());
  EXPECT_TRUE(board->gimbal_can().send(hal::CanFrame{.id = 0x300, .dlc = 8}).has_value());
  while (board->host_can().receive().has_value()) {
  }
  EXPECT_EQ(board->wire().floods_active(), 0U);
  EXPECT_EQ(board->wire().counters().flood_frames, 10U);  // 1 kHz for 10 ms
}

TEST(FaultInjector, InsWindowsSetTheNodeAndLeaveKindsTheScheduleLacksAlone) {
  auto board = started_board();
  board->set_ins_silent(true);  // the caller's own setting
  auto inj = FaultInjector::create(
      *board, one({.time_s = 0.0, .kind = FaultKind::kInsStale, .duration_s = 1.0, .age_s = 0.08}));
  ASSERT_TRUE(inj.has_value());
  ASSERT_TRUE(inj->before_tick(0.0).has_value());
  // No silence in the schedule: the board stays silent as the caller set it.
  board->advance_to(200'000'000);
  EXPECT_EQ(board->wire().counters().frames, 0U);
  board->set_ins_silent(false);
  board->advance_to(210'000'000);
  drivers::can::GimbalReceiver rx(drivers::can::RxConfig{.max_age_us = 500'000});
  EXPECT_GT(drivers::can::drain(board->host_can(), rx, 64), 0U);
  const auto& a1 = rx.latest<drivers::can::InsAttitude1>();
  ASSERT_TRUE(a1.valid);
  EXPECT_NEAR(static_cast<double>(a1.rx_time_us - a1.validity_time_us), 80'000.0, 1.0);
  ASSERT_TRUE(inj->before_tick(1.0).has_value());  // the stale window is over
  EXPECT_FALSE(inj->active());
}

TEST(FaultInjector, RefusesAnInvalidScheduleAndCanFaultsWithoutTheSimulatedWire) {
  auto board = started_board();
  auto bad = FaultInjector::create(*board, one({.time_s = -1.0, .kind = FaultKind::kDtgCrc}));
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().find("fault schedule: faults.event[0].time_s: must be in"),
            std::string::npos)
      << bad.error();
  auto external = started_board(SimBoard::Can::kExternal);
  sim::FaultSchedule s;
  s.events.push_back({.time_s = 1.0, .kind = FaultKind::kDtgCrc});
  s.events.push_back({.time_s = 2.0, .kind = FaultKind::kInsSilence, .duration_s = 1.0});
  auto no_wire = FaultInjector::create(*external, s);
  ASSERT_FALSE(no_wire.has_value());
  EXPECT_EQ(no_wire.error(),
            "faults.event[1] (ins_silence): needs the simulated CAN wire and INS (the board's "
            "CAN is external)");
  EXPECT_TRUE(FaultInjector::create(*external, one(s.events[0])).has_value());
}

TEST(FaultInjector, BeforeNextTickWaitsForTheScenario) {
  auto b = SimBoard::create(sim::default_config());
  ASSERT_TRUE(b.has_value());
  SimBoard& board = **b;
  auto inj = FaultInjector::create(board, one({.time_s = 0.0, .kind = FaultKind::kDtgCrc}));
  ASSERT_TRUE(inj.has_value());
  ASSERT_TRUE(inj->before_next_tick().has_value());
  EXPECT_EQ(board.dtg_spi().pending_injections(), 0);  // not started: nothing
  board.start_scenario(0);
  ASSERT_TRUE(inj->before_next_tick().has_value());
  EXPECT_EQ(board.dtg_spi().pending_injections(), 1);
}

}  // namespace
}  // namespace gimbal::sim::lockstep
