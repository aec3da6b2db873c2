// The INS sample is assembled from the four frames of one validity time, once.
#include "gimbal/drivers/can/ins_sample.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace gimbal::drivers::can {
namespace {

class InsSampleTest : public ::testing::Test {
 protected:
  GimbalReceiver rx{RxConfig{50'000, 1'000, 3}};
  HostTransmitter tx;
  InsSampleAssembler assembler;

  static std::uint32_t tag(std::uint64_t t_us) {
    return static_cast<std::uint32_t>(t_us % kTimeTagModulo);
  }
  void send_a1(std::uint64_t valid_us, std::uint64_t rx_us, double roll) {
    InsAttitude1 m;
    m.time_tag_us = tag(valid_us);
    m.roll_rad = roll;
    m.pitch_rad = -0.2;
    ASSERT_TRUE(is_accepted(rx.receive(tx.encode_next(m), rx_us)));
  }
  void send_a2(std::uint64_t valid_us, std::uint64_t rx_us) {
    InsAttitude2 m;
    m.time_tag_us = tag(valid_us);
    m.heading_rad = 1.0;
    m.attitude_valid = true;
    m.aligned = true;
    ASSERT_TRUE(is_accepted(rx.receive(tx.encode_next(m), rx_us)));
  }
  void send_r1(std::uint64_t valid_us, std::uint64_t rx_us) {
    InsRates1 m;
    m.time_tag_us = tag(valid_us);
    m.p_rad_s = 0.01;
    m.q_rad_s = -0.02;
    ASSERT_TRUE(is_accepted(rx.receive(tx.encode_next(m), rx_us)));
  }
  void send_r2(std::uint64_t valid_us, std::uint64_t rx_us) {
    InsRates2 m;
    m.time_tag_us = tag(valid_us);
    m.r_rad_s = 0.03;
    ASSERT_TRUE(is_accepted(rx.receive(tx.encode_next(m), rx_us)));
  }
};

TEST_F(InsSampleTest, CompleteSampleIsPublishedOnceWithItsTimes) {
  const std::uint64_t t = 5'000'000;
  InsSample s;
  send_a1(t, t + 20'000, 0.3);
  send_a2(t, t + 20'100);
  EXPECT_FALSE(assembler.poll(rx, s));
  send_r1(t, t + 20'200);
  send_r2(t, t + 20'300);
  ASSERT_TRUE(assembler.poll(rx, s));
  EXPECT_EQ(s.validity_time_us, t);
  EXPECT_EQ(s.rx_time_us, t + 20'300);
  EXPECT_NEAR(s.roll_rad, 0.3, 1e-4);
  EXPECT_NEAR(s.heading_rad, 1.0, 1e-4);
  EXPECT_NEAR(s.q_rad_s, -0.02, 1e-4);
  EXPECT_TRUE(s.r_valid);
  EXPECT_NEAR(s.r_rad_s, 0.03, 1e-4);
  EXPECT_TRUE(s.attitude_valid && s.aligned);
  EXPECT_FALSE(assembler.poll(rx, s));  // not twice
  EXPECT_EQ(assembler.published(), 1U);
}

TEST_F(InsSampleTest, MixedSamplesAreNotCombinedAndMissingRIsFlagged) {
  const std::uint64_t t = 5'000'000;
  InsSample s;
  send_a1(t, t + 1000, 0.3);
  send_a2(t, t + 1000);
  send_r1(t - 5000, t + 1000);  // the previous sample's rates
  EXPECT_FALSE(assembler.poll(rx, s));
  send_r1(t, t + 1100);
  ASSERT_TRUE(assembler.poll(rx, s));
  EXPECT_FALSE(s.r_valid);  // INS_Rates2 of this sample never came
}

TEST_F(InsSampleTest, RatesTwoArrivingAfterThePublishCompletesThePublishedSample) {
  // On a real bus INS_Rates2 (the last frame) often comes a tick after INS_Rates1.
  const std::uint64_t t = 5'000'000;
  InsSample s;
  send_a1(t, t + 1000, 0.3);
  send_a2(t, t + 1000);
  send_r1(t, t + 1100);
  ASSERT_TRUE(assembler.poll(rx, s));
  EXPECT_FALSE(s.r_valid);
  EXPECT_FALSE(InsSampleAssembler::complete_r(rx, s));  // no INS_Rates2 yet
  send_r2(t - 5000, t + 1200);                          // the previous sample's: not this one's
  EXPECT_FALSE(InsSampleAssembler::complete_r(rx, s));
  EXPECT_FALSE(s.r_valid);
  send_r2(t, t + 1400);
  ASSERT_TRUE(InsSampleAssembler::complete_r(rx, s));
  EXPECT_TRUE(s.r_valid);
  EXPECT_NEAR(s.r_rad_s, 0.03, 1e-4);
  EXPECT_EQ(s.rx_time_us, t + 1400);
  EXPECT_EQ(s.validity_time_us, t);
  EXPECT_FALSE(InsSampleAssembler::complete_r(rx, s));  // once
  EXPECT_FALSE(assembler.poll(rx, s));                  // and no second publish
  EXPECT_EQ(assembler.published(), 1U);
}

}  // namespace
}  // namespace gimbal::drivers::can
