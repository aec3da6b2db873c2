// InsInput: complete samples are queued as fixes (ns), unusable ones are counted, the queue
// keeps the newest eight, at(now) is fresh only within the timeout and gives p, q, r and C_n_b
// only when their validity allows, a late INS_Rates2 completes r, refused INS frames are
// counted.
#include "gimbal/firmware/ins/ins_input.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/estimator/rotation.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;

constexpr std::uint64_t kInsTimeout_ns = 100'000'000;
constexpr double kInsAngleLsb = 2.0 * std::numbers::pi / 65536.0;  // 16-bit full turn
constexpr double kInsRateLsb = 1e-3;                               // well above 1/128 deg/s

struct SampleSpec {
  double roll = 0.3;
  double pitch = -0.2;
  double heading = 1.0;
  double p = 0.01;
  double q = -0.02;
  double r = 0.03;
  bool attitude_valid = true;
  bool heading_valid = true;
  bool rates_valid = true;
  bool time_synced = true;
};

class InsInputTest : public ::testing::Test {
 protected:
  void SetUp() override { ins.reset(kInsTimeout_ns); }

  static std::uint32_t tag(std::uint64_t t_us) {
    return static_cast<std::uint32_t>(t_us % can::kTimeTagModulo);
  }
  void feed(const can::RawFrame& f, std::uint64_t rx_us) {
    ASSERT_TRUE(can::is_accepted(rx.receive(f, rx_us)));
  }
  void send_attitude(std::uint64_t valid_us, std::uint64_t rx_us, const SampleSpec& s = {}) {
    feed(tx.encode_next(can::InsAttitude1{
             .time_tag_us = tag(valid_us), .roll_rad = s.roll, .pitch_rad = s.pitch}),
         rx_us);
    can::InsAttitude2 a2;
    a2.time_tag_us = tag(valid_us);
    a2.heading_rad = s.heading;
    a2.attitude_valid = s.attitude_valid;
    a2.heading_valid = s.heading_valid;
    a2.rates_valid = s.rates_valid;
    a2.time_synced = s.time_synced;
    a2.aligned = true;
    feed(tx.encode_next(a2), rx_us);
  }
  void send_rates1(std::uint64_t valid_us, std::uint64_t rx_us, const SampleSpec& s = {}) {
    feed(tx.encode_next(
             can::InsRates1{.time_tag_us = tag(valid_us), .p_rad_s = s.p, .q_rad_s = s.q}),
         rx_us);
  }
  void send_rates2(std::uint64_t valid_us, std::uint64_t rx_us, const SampleSpec& s = {}) {
    feed(tx.encode_next(can::InsRates2{.time_tag_us = tag(valid_us), .r_rad_s = s.r}), rx_us);
  }
  /// All four frames received at rx_us, then one poll.
  void sample(std::uint64_t valid_us, std::uint64_t rx_us, const SampleSpec& s = {}) {
    send_attitude(valid_us, rx_us, s);
    send_rates1(valid_us, rx_us, s);
    send_rates2(valid_us, rx_us, s);
    ins.poll(rx);
  }

  can::GimbalReceiver rx{can::RxConfig{}};
  can::HostTransmitter tx;
  InsInput ins;
};

TEST_F(InsInputTest, CompleteSampleIsQueuedAsAFixWithItsTimesInNs) {
  const std::uint64_t t_us = 5'000'000;
  send_attitude(t_us, t_us + 1'800);
  send_rates1(t_us, t_us + 2'000);
  send_rates2(t_us, t_us + 2'000);
  EXPECT_TRUE(ins.fixes().empty());
  ins.poll(rx);

  ASSERT_EQ(ins.fixes().size(), 1U);
  const InsFix& f = ins.fixes()[0];
  EXPECT_EQ(f.validity_ns, t_us * 1000U);
  EXPECT_EQ(f.rx_ns, (t_us + 2'000) * 1000U);
  EXPECT_NEAR(f.attitude.roll_rad, 0.3, kInsAngleLsb);
  EXPECT_NEAR(f.attitude.pitch_rad, -0.2, kInsAngleLsb);
  EXPECT_NEAR(f.attitude.heading_rad, 1.0, kInsAngleLsb);
  EXPECT_EQ(ins.counters().samples, 1U);
  EXPECT_EQ(ins.counters().unusable, 0U);
  EXPECT_TRUE(ins.seen());
  EXPECT_TRUE(ins.latest_usable());
  EXPECT_EQ(ins.last_rx_ns(), (t_us + 2'000) * 1000U);

  ins.poll(rx);  // nothing new: not queued twice
  EXPECT_EQ(ins.fixes().size(), 1U);
  ins.clear_fixes();
  EXPECT_TRUE(ins.fixes().empty());
}

TEST_F(InsInputTest, UnusableSamplesAreCountedAndNotQueued) {
  SampleSpec no_attitude;
  no_attitude.attitude_valid = false;
  SampleSpec no_heading;
  no_heading.heading_valid = false;
  SampleSpec not_synced;
  not_synced.time_synced = false;
  const std::uint64_t t_us = 5'000'000;
  sample(t_us, t_us + 1'000, no_attitude);
  sample(t_us + 5'000, t_us + 6'000, no_heading);
  sample(t_us + 10'000, t_us + 11'000, not_synced);
  EXPECT_EQ(ins.counters().samples, 3U);
  EXPECT_EQ(ins.counters().unusable, 3U);
  EXPECT_TRUE(ins.fixes().empty());
  EXPECT_FALSE(ins.latest_usable());

  SampleSpec no_rates;  // rates invalid: the attitude may still be fused
  no_rates.rates_valid = false;
  sample(t_us + 15'000, t_us + 16'000, no_rates);
  EXPECT_EQ(ins.counters().unusable, 3U);
  EXPECT_EQ(ins.fixes().size(), 1U);
}

TEST_F(InsInputTest, TheNinthFixDropsTheOldestAndCountsAnOverflow) {
  const std::uint64_t t0_us = 5'000'000;
  for (std::uint64_t i = 0; i < InsInput::kQueue; ++i) {
    sample(t0_us + i * 5'000, t0_us + i * 5'000 + 1'000);
  }
  ASSERT_EQ(ins.fixes().size(), InsInput::kQueue);
  EXPECT_EQ(ins.counters().queue_overflows, 0U);

  const std::uint64_t t9_us = t0_us + InsInput::kQueue * 5'000;
  sample(t9_us, t9_us + 1'000);
  ASSERT_EQ(ins.fixes().size(), InsInput::kQueue);
  EXPECT_EQ(ins.counters().queue_overflows, 1U);
  EXPECT_EQ(ins.counters().samples, InsInput::kQueue + 1);
  // Oldest dropped, arrival order kept.
  for (std::size_t i = 0; i < InsInput::kQueue; ++i) {
    EXPECT_EQ(ins.fixes()[i].validity_ns, (t0_us + (i + 1) * 5'000) * 1000U) << i;
  }
}

TEST_F(InsInputTest, AtIsFreshOnlyWithinTheTimeout) {
  const std::uint64_t t_us = 5'000'000;
  const std::uint64_t rx_ns = (t_us + 1'000) * 1000U;
  EXPECT_FALSE(ins.at(rx_ns).fresh);  // nothing seen yet
  sample(t_us, t_us + 1'000);

  const InsNow at_edge = ins.at(rx_ns + kInsTimeout_ns);
  EXPECT_TRUE(at_edge.fresh);
  EXPECT_TRUE(at_edge.rates_valid);
  EXPECT_TRUE(at_edge.attitude_valid);
  EXPECT_NEAR(at_edge.p_rad_s, 0.01, kInsRateLsb);
  EXPECT_NEAR(at_edge.q_rad_s, -0.02, kInsRateLsb);
  EXPECT_NEAR(at_edge.r_rad_s, 0.03, kInsRateLsb);

  const InsNow stale = ins.at(rx_ns + kInsTimeout_ns + 1);
  EXPECT_FALSE(stale.fresh);
  EXPECT_FALSE(ins.fresh(rx_ns + kInsTimeout_ns + 1));
  EXPECT_FALSE(stale.rates_valid);
  EXPECT_FALSE(stale.attitude_valid);
  EXPECT_EQ(stale.p_rad_s, 0.0);
  EXPECT_EQ(stale.q_rad_s, 0.0);
  EXPECT_EQ(stale.r_rad_s, 0.0);
  EXPECT_EQ(stale.C_n_b, est::Mat3::Identity());

  EXPECT_FALSE(ins.at(rx_ns - 1).fresh);  // before the receive time
}

TEST_F(InsInputTest, PQOnlyWhenTheRatesAreValid) {
  SampleSpec no_rates;
  no_rates.rates_valid = false;
  const std::uint64_t t_us = 5'000'000;
  sample(t_us, t_us + 1'000, no_rates);
  const InsNow n = ins.at((t_us + 2'000) * 1000U);
  EXPECT_TRUE(n.fresh);
  EXPECT_FALSE(n.rates_valid);
  EXPECT_EQ(n.p_rad_s, 0.0);
  EXPECT_EQ(n.q_rad_s, 0.0);
  EXPECT_EQ(n.r_rad_s, 0.0);  // r goes with p, q
  EXPECT_TRUE(n.attitude_valid);
}

TEST_F(InsInputTest, LateRatesTwoCompletesRInALaterPoll) {
  const std::uint64_t t_us = 5'000'000;
  const SampleSpec s;
  send_attitude(t_us, t_us + 1'000, s);
  send_rates1(t_us, t_us + 1'100, s);
  ins.poll(rx);
  ASSERT_EQ(ins.fixes().size(), 1U);
  const std::uint64_t now_ns = (t_us + 1'500) * 1000U;
  EXPECT_TRUE(ins.at(now_ns).rates_valid);
  EXPECT_EQ(ins.at(now_ns).r_rad_s, 0.0);  // no INS_Rates2 yet
  EXPECT_FALSE(ins.latest().r_valid);

  send_rates2(t_us, t_us + 1'400, s);  // arrives a tick later
  ins.poll(rx);
  EXPECT_TRUE(ins.latest().r_valid);
  EXPECT_NEAR(ins.at(now_ns).r_rad_s, 0.03, kInsRateLsb);
  EXPECT_EQ(ins.fixes().size(), 1U);  // the sample is not queued twice
  EXPECT_EQ(ins.counters().samples, 1U);
}

TEST_F(InsInputTest, TheNewestRIsHeldUntilTheNextSamplesOwnArrives) {
  const std::uint64_t t_us = 5'000'000;
  SampleSpec first;
  first.r = 0.03;
  sample(t_us, t_us + 1'000, first);
  SampleSpec second;
  second.r = -0.05;
  const std::uint64_t t2_us = t_us + 5'000;
  send_attitude(t2_us, t2_us + 1'000, second);
  send_rates1(t2_us, t2_us + 1'000, second);
  ins.poll(rx);
  const std::uint64_t now_ns = (t2_us + 1'200) * 1000U;
  EXPECT_NEAR(ins.at(now_ns).r_rad_s, 0.03, kInsRateLsb);  // the previous sample's r
  send_rates2(t2_us, t2_us + 1'300, second);
  ins.poll(rx);
  EXPECT_NEAR(ins.at(now_ns + 200'000).r_rad_s, -0.05, kInsRateLsb);
}

TEST_F(InsInputTest, CnbOnlyWhenTheAttitudeIsValid) {
  const std::uint64_t t_us = 5'000'000;
  sample(t_us, t_us + 1'000);
  const InsNow n = ins.at((t_us + 1'000) * 1000U);
  ASSERT_TRUE(n.attitude_valid);
  const can::InsSample& s = ins.latest();
  EXPECT_TRUE(
      n.C_n_b.isApprox(est::C_n_b_from_euler(s.roll_rad, s.pitch_rad, s.heading_rad), 1e-15));
  EXPECT_GT((n.C_n_b - est::Mat3::Identity()).norm(), 0.1);

  SampleSpec no_heading;
  no_heading.heading_valid = false;
  const std::uint64_t t2_us = t_us + 5'000;
  sample(t2_us, t2_us + 1'000, no_heading);
  const InsNow m = ins.at((t2_us + 1'000) * 1000U);
  EXPECT_TRUE(m.fresh);
  EXPECT_FALSE(m.attitude_valid);
  EXPECT_EQ(m.C_n_b, est::Mat3::Identity());
  EXPECT_TRUE(m.rates_valid);  // the rates stay usable
}

TEST_F(InsInputTest, RejectedTotalCountsRefusedInsFramesOnly) {
  const std::uint64_t t_us = 5'000'000;
  EXPECT_EQ(InsInput::rejected_total(rx), 0U);
  can::RawFrame bad = tx.encode_next(can::InsRates1{.time_tag_us = tag(t_us)});
  bad.data[5] ^= 0x10;  // corrupt a payload byte: the CRC no longer matches
  EXPECT_EQ(rx.receive(bad, t_us + 1'000), can::RxVerdict::kBadCrc);
  EXPECT_EQ(InsInput::rejected_total(rx), 1U);

  can::RawFrame stale = tx.encode_next(can::InsAttitude1{.time_tag_us = tag(t_us)});
  EXPECT_EQ(rx.receive(stale, t_us + 200'000), can::RxVerdict::kStale);
  EXPECT_EQ(InsInput::rejected_total(rx), 2U);

  can::RawFrame cmd = tx.encode_next(can::CmdMode{});  // a command, not an INS frame
  cmd.data[4] ^= 0x01;
  EXPECT_EQ(rx.receive(cmd, t_us + 1'000), can::RxVerdict::kBadCrc);
  EXPECT_EQ(InsInput::rejected_total(rx), 2U);
  EXPECT_EQ(rx.counters().rejected(), 3U);
}

TEST_F(InsInputTest, ResetForgetsTheSamplesAndTheQueue) {
  const std::uint64_t t_us = 5'000'000;
  sample(t_us, t_us + 1'000);
  ASSERT_TRUE(ins.seen());
  ins.reset(kInsTimeout_ns);
  EXPECT_FALSE(ins.seen());
  EXPECT_TRUE(ins.fixes().empty());
  EXPECT_EQ(ins.counters().samples, 0U);
  EXPECT_FALSE(ins.at((t_us + 1'000) * 1000U).fresh);
}

}  // namespace
}  // namespace gimbal::fw
