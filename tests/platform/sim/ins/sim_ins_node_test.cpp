// SimInsNode's own faults as the gimbal's CAN receiver sees them: stale time tags (accepted
// with the older validity time while within the age limit, refused as stale beyond it) and a
// frozen rolling counter (refused as repeats until it moves again).
#include "gimbal/platform/sim/sim_ins_node.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::sim {
namespace {

namespace dc = drivers::can;
namespace sc = gimbal::sim::can;

constexpr std::uint64_t kEpochNs = 1'000'000'000;

class SimInsNodeTest : public ::testing::Test {
 protected:
  sc::ManualClock clock;
  sc::SimCanWire wire{clock};
  sc::SimCanNode ins_port{wire, 16};
  sc::SimCanNode gimbal{wire, 128};
  SimInsNode node{ins_port, SimInsNodeConfig{.scenario_epoch_ns = kEpochNs}};
  dc::GimbalReceiver rx{dc::RxConfig{50'000, 1'000, 3}};
  double t_s = 0.0;

  /// One sample valid now (scenario time t_s), received at once; then 5 ms pass.
  void send_one() {
    clock.set_ns(kEpochNs + static_cast<std::uint64_t>(t_s * 1e9));
    gimbal::sim::InsSample s;
    s.validity_time_s = t_s;
    s.receive_time_s = t_s;
    s.roll_rad = 0.01;
    ASSERT_TRUE(node.send(s).has_value());
    (void)dc::drain(gimbal, rx, 16);
    t_s += 0.005;
  }
  const dc::RxCounters& a1() const { return rx.counters_of<dc::InsAttitude1>(); }
};

TEST_F(SimInsNodeTest, CleanSamplesAreAcceptedWithTheirValidityTime) {
  for (int i = 0; i < 3; ++i) {
    send_one();
  }
  EXPECT_EQ(rx.counters().accepted, 12U);
  EXPECT_EQ(rx.counters().rejected(), 0U);
  EXPECT_EQ(rx.latest<dc::InsAttitude1>().validity_time_us, (kEpochNs + 10'000'000) / 1000U);
}

TEST_F(SimInsNodeTest, StaleTagsAreOlderWithinTheAgeLimitAndRefusedBeyondIt) {
  send_one();
  node.set_time_tag_lag_us(20'000);
  send_one();
  EXPECT_EQ(a1().accepted, 2U);
  EXPECT_EQ(rx.latest<dc::InsAttitude1>().validity_time_us,
            (kEpochNs + 5'000'000) / 1000U - 20'000);
  node.set_time_tag_lag_us(80'000);  // beyond the 50 ms the receiver accepts
  send_one();
  EXPECT_EQ(a1().stale, 1U);
  EXPECT_EQ(rx.counters().stale, 4U);
  node.set_time_tag_lag_us(0);
  send_one();
  EXPECT_EQ(a1().accepted, 3U);
}

TEST_F(SimInsNodeTest, AFrozenCounterIsARepeatUntilItMovesAgain) {
  send_one();
  node.freeze_counters(true);
  send_one();  // counter 1: a step of one, accepted
  send_one();  // counter 1 again
  send_one();
  EXPECT_EQ(a1().accepted, 2U);
  EXPECT_EQ(a1().repeated_counter, 2U);
  EXPECT_EQ(rx.counters().repeated_counter, 8U);  // all four messages
  node.freeze_counters(false);
  send_one();  // counter 2: on from the frozen value
  send_one();  // counter 3
  EXPECT_EQ(a1().repeated_counter, 2U);
  EXPECT_EQ(a1().accepted, 4U);
  EXPECT_EQ(a1().accepted_after_gap, 0U);
}

}  // namespace
}  // namespace gimbal::sim
