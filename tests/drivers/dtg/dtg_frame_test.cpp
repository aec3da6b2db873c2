// The pure frame functions against worked numbers (docs/protocols/dtg-spi.md, section
// "Worked example") and at the wrap-around and saturation edges.
#include "gimbal/drivers/dtg/dtg_frame.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace gimbal::drivers::dtg {
namespace {

using Bytes = std::array<std::uint8_t, kFrameBytes>;

// Status 0xA101 (marker, RUNNING, DATA_VALID), counter 0xFFFF, y = +1234567 LSB,
// z = -7654321 LSB, 25.5 degC, reply to a NOP; CRC 0x3961.
constexpr Bytes kWorkedData = {0xA1, 0x01, 0xFF, 0xFF, 0x00, 0x12, 0xD6, 0x87, 0xFF, 0x8B,
                               0x34, 0x4F, 0x0C, 0xC0, 0x3C, 0x00, 0x00, 0x00, 0x39, 0x61};

TEST(DtgCrc, MatchesTheCcittFalseCheckValue) {
  constexpr std::array<std::uint8_t, 9> ascii = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16(ascii), 0x29B1);
}

TEST(DtgCrc, AllZeroAndAllOneFramesFail) {
  Bytes zero{};
  Bytes ones{};
  ones.fill(0xFF);
  // The CRC of the covered bytes is not what the all-equal frame carries in 18..19.
  EXPECT_EQ(crc16(std::span(zero).first<kDataCrcOffset>()), 0x45AB);
  EXPECT_EQ(crc16(std::span(ones).first<kDataCrcOffset>()), 0x0041);
  EXPECT_EQ(crc16(std::span(zero).first<kCommandBytes>()), 0x84C0);
  EXPECT_EQ(crc16(std::span(ones).first<kCommandBytes>()), 0x1D0F);
  EXPECT_EQ(check_data_frame(zero), FrameCheck::kAllZero);
  EXPECT_EQ(check_data_frame(ones), FrameCheck::kAllOne);
  EXPECT_EQ(decode_command(zero).check, FrameCheck::kAllZero);
  EXPECT_EQ(decode_command(ones).check, FrameCheck::kAllOne);
}

TEST(DtgDataFrame, DecodesTheWorkedExample) {
  ASSERT_EQ(check_data_frame(kWorkedData), FrameCheck::kOk);
  const DataFrame f = decode_data_frame(kWorkedData);
  EXPECT_EQ(f.status, 0xA101);
  EXPECT_EQ(f.counter, 0xFFFF);
  EXPECT_EQ(f.dtheta_y_lsb, 1234567);
  EXPECT_EQ(f.dtheta_z_lsb, -7654321);
  EXPECT_EQ(f.temperature_lsb, 3264);
  EXPECT_DOUBLE_EQ(temperature_c(f.temperature_lsb), 25.5);
  EXPECT_EQ(f.reply_cmd, static_cast<std::uint8_t>(Cmd::kNop));
}

TEST(DtgDataFrame, EncodesTheWorkedExample) {
  DataFrame f;
  f.status = 0xA101;
  f.counter = 0xFFFF;
  f.dtheta_y_lsb = 1234567;
  f.dtheta_z_lsb = -7654321;
  f.temperature_lsb = 3264;
  f.reply_cmd = static_cast<std::uint8_t>(Cmd::kNop);
  Bytes out{};
  encode_data_frame(f, out);
  EXPECT_EQ(out, kWorkedData);
}

TEST(DtgDataFrame, EverySingleBitFlipIsCaught) {
  for (std::size_t i = 0; i < kFrameBytes * 8; ++i) {
    Bytes b = kWorkedData;
    b[i / 8] = static_cast<std::uint8_t>(b[i / 8] ^ (1U << (i % 8)));
    EXPECT_NE(check_data_frame(b), FrameCheck::kOk) << "bit " << i;
  }
}

TEST(DtgDataFrame, WrongMarkerWithGoodCrcIsRejected) {
  DataFrame f = decode_data_frame(kWorkedData);
  f.status = 0x5101;
  Bytes b{};
  encode_data_frame(f, b);
  EXPECT_EQ(check_data_frame(b), FrameCheck::kBadMarker);
}

TEST(DtgDataFrame, IncrementsSignExtendAtTheInt32Edges) {
  DataFrame f = decode_data_frame(kWorkedData);
  f.dtheta_y_lsb = std::numeric_limits<std::int32_t>::min();
  f.dtheta_z_lsb = std::numeric_limits<std::int32_t>::max();
  Bytes b{};
  encode_data_frame(f, b);
  EXPECT_EQ(b[4], 0x80);
  EXPECT_EQ(b[7], 0x00);
  EXPECT_EQ(b[8], 0x7F);
  EXPECT_EQ(b[11], 0xFF);
  const DataFrame g = decode_data_frame(b);
  EXPECT_EQ(g.dtheta_y_lsb, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(g.dtheta_z_lsb, std::numeric_limits<std::int32_t>::max());
  EXPECT_DOUBLE_EQ(dtheta_rad(g.dtheta_y_lsb), -2.147483648);
  EXPECT_DOUBLE_EQ(dtheta_rad(g.dtheta_z_lsb), 2.147483647);
}

TEST(DtgCommandFrame, EncodesTheWorkedExample) {
  Bytes out{};
  out.fill(0xEE);
  encode_command(Command{Cmd::kWriteReg, static_cast<std::uint8_t>(Reg::kOdr), 2}, out);
  const Bytes expected = {0x57, 0x01, 0x00, 0x02, 0xB7, 0xA4};  // padding zero
  EXPECT_EQ(out, expected);
  const DecodedCommand d = decode_command(out);
  EXPECT_EQ(d.check, FrameCheck::kOk);
  EXPECT_EQ(d.command, (Command{Cmd::kWriteReg, 1, 2}));
  out[3] = 0x03;
  EXPECT_EQ(decode_command(out).check, FrameCheck::kBadCrc);
}

TEST(DtgCommandFrame, MatchesTheSpecsCommandTable) {
  struct Row {
    Command command;
    std::array<std::uint8_t, 6> bytes;
  };
  const auto r = [](Reg reg) { return static_cast<std::uint8_t>(reg); };
  const Row rows[] = {
      {{Cmd::kNop, 0, 0}, {0x3C, 0x00, 0x00, 0x00, 0xE7, 0x1B}},
      {{Cmd::kReset, 0, kResetKey}, {0x5E, 0x00, 0xA5, 0xC3, 0x58, 0x05}},
      {{Cmd::kReadReg, r(Reg::kWhoAmI), 0}, {0x52, 0x00, 0x00, 0x00, 0x1C, 0x93}},
      {{Cmd::kWriteReg, r(Reg::kFilter), 2}, {0x57, 0x02, 0x00, 0x02, 0xEE, 0xF4}},
      {{Cmd::kReadReg, r(Reg::kOdr), 0}, {0x52, 0x01, 0x00, 0x00, 0x2B, 0xA3}},
      {{Cmd::kReadReg, r(Reg::kFilter), 0}, {0x52, 0x02, 0x00, 0x00, 0x72, 0xF3}},
      {{Cmd::kWriteReg, r(Reg::kCtrl), kCtrlSelfTest}, {0x57, 0x03, 0x00, 0x02, 0xD9, 0xC4}},
      {{Cmd::kWriteReg, r(Reg::kCtrl), kCtrlRun}, {0x57, 0x03, 0x00, 0x01, 0xE9, 0xA7}},
  };
  for (const Row& row : rows) {
    Bytes out{};
    encode_command(row.command, out);
    for (std::size_t i = 0; i < kFrameBytes; ++i) {
      EXPECT_EQ(out[i], i < 6 ? row.bytes[i] : 0) << "command " << int(out[0]) << " byte " << i;
    }
  }
}

TEST(DtgCounter, StepWrapsFrom0xFFFFTo0) {
  EXPECT_EQ(counter_step(0xFFFF, 0x0000), 1);
  EXPECT_EQ(counter_step(0xFFFE, 0x0001), 3);
  EXPECT_EQ(counter_step(0x1234, 0x1234), 0);
  EXPECT_EQ(counter_step(0x0000, 0xFFFF), 0xFFFF);
}

TEST(DtgScale, IncrementsRoundToNearestAndSaturate) {
  EXPECT_DOUBLE_EQ(dtheta_rad(1), 1e-9);
  EXPECT_EQ(dtheta_lsb(1.4e-9), 1);
  EXPECT_EQ(dtheta_lsb(1.6e-9), 2);
  EXPECT_EQ(dtheta_lsb(-1.6e-9), -2);
  EXPECT_EQ(dtheta_lsb(1.0e-3), 1'000'000);
  EXPECT_EQ(dtheta_lsb(2.147483647), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(dtheta_lsb(3.0), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(dtheta_lsb(-3.0), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(dtheta_lsb(std::nan("")), 0);
}

TEST(DtgScale, TemperatureEdges) {
  EXPECT_DOUBLE_EQ(temperature_c(std::numeric_limits<std::int16_t>::max()), 255.9921875);
  EXPECT_DOUBLE_EQ(temperature_c(std::numeric_limits<std::int16_t>::min()), -256.0);
  EXPECT_EQ(temperature_lsb(-40.0), -5120);
  EXPECT_EQ(temperature_lsb(300.0), std::numeric_limits<std::int16_t>::max());
  EXPECT_EQ(temperature_lsb(-300.0), std::numeric_limits<std::int16_t>::min());
}

TEST(DtgOdr, PeriodsAreExactNanoseconds) {
  EXPECT_EQ(odr_period_ns(Odr::k500Hz), 2'000'000U);
  EXPECT_EQ(odr_period_ns(Odr::k1000Hz), 1'000'000U);
  EXPECT_EQ(odr_period_ns(Odr::k2000Hz), 500'000U);
  EXPECT_EQ(odr_period_ns(Odr::k4000Hz), 250'000U);
  EXPECT_EQ(filter_bandwidth_hz(Filter::k1000Hz), 1000U);
}

}  // namespace
}  // namespace gimbal::drivers::dtg
