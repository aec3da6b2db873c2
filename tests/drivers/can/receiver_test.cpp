// The receiver rejects and counts every kind of bad frame and never replaces good data.
#include "gimbal/drivers/can/receiver.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace gimbal::drivers::can {
namespace {

constexpr std::uint64_t kT0Us = 10'000'000;  // 10 s after start

InsAttitude1 attitude(double roll_rad, std::uint64_t validity_us) {
  InsAttitude1 m;
  m.roll_rad = roll_rad;
  m.pitch_rad = 0.1;
  m.time_tag_us = static_cast<std::uint32_t>(validity_us % kTimeTagModulo);
  return m;
}

class ReceiverTest : public ::testing::Test {
 protected:
  GimbalReceiver rx{RxConfig{50'000, 1'000, 3}};
  HostTransmitter tx;

  RxVerdict send(const RawFrame& f, std::uint64_t rx_us) { return rx.receive(f, rx_us); }
};

TEST_F(ReceiverTest, GoodFramesAreStoredWithTheUnwrappedValidityTime) {
  const RawFrame f = tx.encode_next(attitude(0.5, kT0Us - 20'000));
  EXPECT_EQ(send(f, kT0Us), RxVerdict::kAccepted);
  const auto& l = rx.latest<InsAttitude1>();
  ASSERT_TRUE(l.valid);
  EXPECT_NEAR(l.value.roll_rad, 0.5, 1e-4);
  EXPECT_EQ(l.validity_time_us, kT0Us - 20'000);
  EXPECT_EQ(l.rx_time_us, kT0Us);
  EXPECT_EQ(rx.counters().accepted, 1U);
  EXPECT_EQ(rx.counters().rejected(), 0U);
}

TEST_F(ReceiverTest, UnknownIdsAndExtendedIdsAreCounted) {
  const RawFrame f = tx.encode_next(attitude(0.5, kT0Us));
  EXPECT_EQ(rx.receive(0x7FF, false, f.data.data(), 8, kT0Us), RxVerdict::kUnknownId);
  EXPECT_EQ(rx.receive(InsAttitude1::kId, true, f.data.data(), 8, kT0Us), RxVerdict::kUnknownId);
  EXPECT_EQ(rx.counters().unknown_id, 2U);
  EXPECT_FALSE(rx.latest<InsAttitude1>().valid);
}

TEST_F(ReceiverTest, WrongLengthIsRejected) {
  const RawFrame f = tx.encode_next(attitude(0.5, kT0Us));
  for (std::uint8_t dlc : {std::uint8_t{0}, std::uint8_t{7}}) {
    EXPECT_EQ(rx.receive(f.id, false, f.data.data(), dlc, kT0Us), RxVerdict::kWrongLength);
  }
  EXPECT_EQ(rx.counters_of<InsAttitude1>().wrong_length, 2U);
}

TEST_F(ReceiverTest, BadCrcIsRejectedAndKeepsTheGoodValue) {
  ASSERT_EQ(send(tx.encode_next(attitude(0.5, kT0Us)), kT0Us), RxVerdict::kAccepted);
  RawFrame bad = tx.encode_next(attitude(-1.0, kT0Us + 5000));
  bad.data[5] ^= 0x10;
  EXPECT_EQ(send(bad, kT0Us + 5000), RxVerdict::kBadCrc);
  EXPECT_NEAR(rx.latest<InsAttitude1>().value.roll_rad, 0.5, 1e-4);
  EXPECT_EQ(rx.counters().bad_crc, 1U);
}

TEST_F(ReceiverTest, CounterFifteenIsInvalid) {
  RawFrame f = encode(attitude(0.5, kT0Us), 0);
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | 0x0FU);
  e2e_p11_protect(InsAttitude1::kId, 15, f.data);  // a valid CRC over counter 15
  EXPECT_EQ(send(f, kT0Us), RxVerdict::kInvalidCounter);
  EXPECT_EQ(rx.counters().invalid_counter, 1U);
}

TEST_F(ReceiverTest, RepeatedCounterIsRejected) {
  const RawFrame f = tx.encode_next(attitude(0.5, kT0Us));
  EXPECT_EQ(send(f, kT0Us), RxVerdict::kAccepted);
  EXPECT_EQ(send(f, kT0Us + 100), RxVerdict::kRepeatedCounter);
  EXPECT_EQ(rx.counters().repeated_counter, 1U);
  EXPECT_EQ(rx.latest<InsAttitude1>().updates, 1U);
}

TEST_F(ReceiverTest, SmallGapIsAcceptedAndCountedLargeJumpResyncsOnTheNextFrame) {
  std::uint64_t t = kT0Us;
  EXPECT_EQ(send(encode(attitude(0.1, t), 0), t), RxVerdict::kAccepted);
  t += 5000;
  EXPECT_EQ(send(encode(attitude(0.2, t), 3), t), RxVerdict::kAcceptedAfterGap);  // 2 lost
  EXPECT_EQ(rx.counters().frames_lost, 2U);
  EXPECT_EQ(rx.counters().accepted_after_gap, 1U);
  t += 5000;
  EXPECT_EQ(send(encode(attitude(0.3, t), 10), t), RxVerdict::kCounterJump);  // step 7 > 3
  EXPECT_NEAR(rx.latest<InsAttitude1>().value.roll_rad, 0.2, 1e-4);
  t += 5000;
  EXPECT_EQ(send(encode(attitude(0.4, t), 11), t), RxVerdict::kAccepted);
  EXPECT_NEAR(rx.latest<InsAttitude1>().value.roll_rad, 0.4, 1e-4);
  t += 5000;
  EXPECT_EQ(send(encode(attitude(0.5, t), 14), t), RxVerdict::kAcceptedAfterGap);  // step 3
  t += 5000;
  EXPECT_EQ(send(encode(attitude(0.6, t), 1), t), RxVerdict::kAcceptedAfterGap);  // 14->1 wraps
  EXPECT_EQ(rx.counters().counter_jump, 1U);
  EXPECT_EQ(rx.counters().frames_lost, 5U);
}

TEST_F(ReceiverTest, StaleAndFutureTimestampsAreRejected) {
  EXPECT_EQ(send(tx.encode_next(attitude(0.1, kT0Us - 50'000)), kT0Us), RxVerdict::kAccepted);
  EXPECT_EQ(send(tx.encode_next(attitude(0.2, kT0Us - 50'001)), kT0Us), RxVerdict::kStale);
  EXPECT_EQ(send(tx.encode_next(attitude(0.3, kT0Us + 1'001)), kT0Us), RxVerdict::kFuture);
  EXPECT_EQ(send(tx.encode_next(attitude(0.4, kT0Us + 1'000)), kT0Us), RxVerdict::kAccepted);
  // Older than half the tag's period cannot be told apart from the future: still rejected.
  EXPECT_EQ(send(tx.encode_next(attitude(0.5, kT0Us - 600'000)), kT0Us), RxVerdict::kFuture);
  EXPECT_EQ(rx.counters().stale, 1U);
  EXPECT_EQ(rx.counters().future, 2U);
  EXPECT_NEAR(rx.latest<InsAttitude1>().value.roll_rad, 0.4, 1e-4);
}

TEST(TimeTag, AgeUnwrapsAcrossTheTwentyBitWrap) {
  EXPECT_EQ(time_tag_age_us(kTimeTagModulo + 100, kTimeTagModulo - 900), 1000);
  EXPECT_EQ(time_tag_age_us(kTimeTagModulo - 100, 400), -500);
  EXPECT_EQ(time_tag_age_us(5000, 5000), 0);
}

TEST_F(ReceiverTest, OutOfRangeCommandIsRejectedButAdvancesTheSequence) {
  CmdMode good;
  good.mode_req = static_cast<std::uint32_t>(Mode::kSlew);
  EXPECT_EQ(send(tx.encode_next(good), kT0Us), RxVerdict::kAccepted);
  RawFrame bad = encode(good, 1);
  write_bits(bad.data, 12, 4, 7);  // unknown mode, CRC made valid again
  e2e_p11_protect(CmdMode::kId, 1, bad.data);
  EXPECT_EQ(send(bad, kT0Us + 1), RxVerdict::kOutOfRange);
  EXPECT_EQ(rx.latest<CmdMode>().value.mode_req, static_cast<std::uint32_t>(Mode::kSlew));
  EXPECT_EQ(send(encode(good, 2), kT0Us + 2), RxVerdict::kAccepted);  // no gap counted
  EXPECT_EQ(rx.counters().out_of_range, 1U);
  EXPECT_EQ(rx.counters().frames_lost, 0U);
}

TEST_F(ReceiverTest, DataIdOfAnotherMessageFailsTheCrc) {
  // A CmdCage payload sent under CmdMode's identifier (masquerade) is a CRC failure.
  CmdCage c;
  c.az_rad = 0.1;
  RawFrame f = encode(c, 0);
  f.id = CmdMode::kId;
  EXPECT_EQ(send(f, kT0Us), RxVerdict::kBadCrc);
}

}  // namespace
}  // namespace gimbal::drivers::can
