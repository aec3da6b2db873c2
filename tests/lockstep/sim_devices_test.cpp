// The simulated devices of the lock-step board that have no firmware driver of their own to
// test them through: the clock (platform/sim/clock), the amplifiers (platform/sim/torque) and
// the INS node on the simulated CAN wire (platform/sim/ins).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_ins_node.hpp"
#include "gimbal/platform/sim/sim_torque_output.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::sim::lockstep {
namespace {

TEST(SimClock, MovesOnlyForwardAndOnlyWhenTold) {
  sim::SimClock clock(100);
  hal::MonotonicClock& c = clock;
  EXPECT_EQ(c.now_ns(), 100U);
  clock.advance_ns(50);
  EXPECT_EQ(c.now_ns(), 150U);
  EXPECT_TRUE(clock.set_ns(1000));
  EXPECT_FALSE(clock.set_ns(999));  // refused: never backwards
  EXPECT_EQ(c.now_ns(), 1000U);
}

TEST(SimTorqueOutput, AppliesTheLastCommandOnlyWhileEnabled) {
  sim::SimTorqueOutput out;
  EXPECT_FALSE(out.command({1.0, 2.0}).has_value());  // not enabled yet
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);
  ASSERT_TRUE(out.set_limits(5.0, 4.0).has_value());
  ASSERT_TRUE(out.enable(true).has_value());
  ASSERT_TRUE(out.command({1.0, -9.0}).has_value());
  EXPECT_EQ(out.applied().tau_a_N_m, 1.0);
  EXPECT_EQ(out.applied().tau_e_N_m, -4.0);  // clamped by the hal contract
  EXPECT_EQ(out.counters().clamped, 1U);
  ASSERT_TRUE(out.enable(false).has_value());
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);  // disabled: zero torque
  ASSERT_TRUE(out.enable(true).has_value());
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);  // re-enabled: nothing stale
  ASSERT_TRUE(out.command({2.0, 1.0}).has_value());
  out.fail_next_commands(1);
  EXPECT_FALSE(out.command({3.0, 3.0}).has_value());  // failed write: disabled, zero
  EXPECT_FALSE(out.enabled());
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);
  EXPECT_EQ(out.applied().tau_e_N_m, 0.0);
  ASSERT_TRUE(out.enable(true).has_value());
  EXPECT_FALSE(out.command({std::nan(""), 0.0}).has_value());  // non-finite: zero
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);
  EXPECT_EQ(out.failed_writes(), 1U);
}

TEST(SimInsNode, SamplesReachTheAssemblerThroughTheBusWithTheirValidityTime) {
  sim::SimClock clock(0);
  sim::can::SimCanWire wire(clock);
  sim::can::SimCanNode ins_port(wire, 16);
  sim::can::SimCanNode gimbal_port(wire, 16);
  sim::SimInsNode node(ins_port, {.scenario_epoch_ns = 2'000'000'000});
  drivers::can::GimbalReceiver rx;
  drivers::can::InsSampleAssembler assembler;
  for (int i = 0; i < 300; ++i) {  // 1.5 s: the 20-bit tag wraps once
    const double t_s = 0.005 * i;
    ASSERT_TRUE(clock.set_ns(2'000'000'000 + static_cast<std::uint64_t>(i) * 5'000'000));
    sim::InsSample s;
    s.validity_time_s = t_s;
    s.receive_time_s = t_s;
    s.roll_rad = 0.1;
    s.pitch_rad = -0.2;
    s.yaw_rad = -0.5;  // sent as a 0..2 pi heading
    s.w_b_0_b_rad_s = Eigen::Vector3d(0.01, -0.02, 0.03);
    ASSERT_TRUE(node.send(s).has_value());
    EXPECT_EQ(drivers::can::drain(gimbal_port, rx, 16), 4U);
    drivers::can::InsSample out;
    ASSERT_TRUE(assembler.poll(rx, out)) << i;
    EXPECT_EQ(out.validity_time_us, 2'000'000U + static_cast<std::uint64_t>(i) * 5'000U);
    EXPECT_NEAR(out.roll_rad, 0.1, 1e-4);
    EXPECT_NEAR(out.pitch_rad, -0.2, 1e-4);
    EXPECT_NEAR(std::remainder(out.heading_rad + 0.5, 2.0 * std::numbers::pi), 0.0, 1e-4);
    EXPECT_NEAR(out.q_rad_s, -0.02, 1.5e-4);
    EXPECT_TRUE(out.r_valid);
    EXPECT_TRUE(out.time_synced && out.attitude_valid && out.heading_valid && out.rates_valid);
  }
  EXPECT_EQ(rx.counters().rejected(), 0U);
  EXPECT_EQ(rx.counters().accepted, 1200U);
  EXPECT_EQ(node.counters().frames_sent, 1200U);
  EXPECT_EQ(node.counters().send_failures, 0U);
}

}  // namespace
}  // namespace gimbal::sim::lockstep
