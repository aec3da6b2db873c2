// Codec round trips for every DBC message, worked bytes, saturation, wrap and range rejection.
#include "gimbal/drivers/can/codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "can_test_support.hpp"

namespace gimbal::drivers::can {
namespace {

template <class L>
struct ToTypes;
template <class... M>
struct ToTypes<MessageList<M...>> {
  using type = ::testing::Types<M...>;
};

template <class M, std::size_t I, class Tuple>
void expect_field_near(const Tuple& ra, const Tuple& rb) {
  const SignalSpec& s = M::kSignals[I];
  using T = std::remove_cvref_t<std::tuple_element_t<I, Tuple>>;
  if constexpr (std::is_same_v<T, double>) {
    EXPECT_NEAR(std::get<I>(ra), std::get<I>(rb), 0.5 * s.factor * s.si_per_unit + 1e-12)
        << M::kName << "." << s.name;
  } else {
    EXPECT_EQ(std::get<I>(ra), std::get<I>(rb)) << M::kName << "." << s.name;
  }
}

template <class M, class Tuple, std::size_t... I>
void expect_fields_near(const Tuple& ra, const Tuple& rb, std::index_sequence<I...>) {
  (expect_field_near<M, I>(ra, rb), ...);
}

template <class M>
void expect_same_within_resolution(M a, M b) {
  expect_fields_near<M>(a.fields(), b.fields(), std::make_index_sequence<M::kSignals.size()>{});
}

template <class M>
class CodecRoundTrip : public ::testing::Test {};
TYPED_TEST_SUITE(CodecRoundTrip, ToTypes<AllMessages>::type);

TYPED_TEST(CodecRoundTrip, EverySignalSurvivesAtRangeEdgesAndInside) {
  using M = TypeParam;
  for (double frac : {0.0, 0.1, 0.25, 0.5, 0.77, 1.0}) {
    const M m = test::make_at<M>(frac);
    std::uint8_t saturated = 99;
    const RawFrame f = encode(m, 4, &saturated);
    EXPECT_EQ(saturated, 0) << "frac " << frac;
    EXPECT_EQ(f.id, M::kId);
    EXPECT_EQ(f.dlc, 8);
    EXPECT_TRUE(check_e2e_crc(M::kId, f.data));
    EXPECT_EQ(e2e_p11_counter(f.data), 4);
    M out{};
    ASSERT_EQ(unpack(f.data, out), DecodeStatus::kOk) << "frac " << frac;
    expect_same_within_resolution(m, out);
  }
}

TYPED_TEST(CodecRoundTrip, SignalsDoNotOverlapEachOtherOrTheE2eHeader) {
  using M = TypeParam;
  std::uint64_t used = 0xFFFU;  // CRC (bits 0..7) and counter (8..11)
  for (const SignalSpec& s : M::kSignals) {
    ASSERT_LE(s.start_bit + s.length, 64) << s.name;
    const std::uint64_t bits = (s.length == 64 ? ~0ULL : ((1ULL << s.length) - 1U)) << s.start_bit;
    EXPECT_EQ(used & bits, 0U) << M::kName << "." << s.name;
    used |= bits;
  }
}

TEST(Codec, InsAttitude1WorkedBytes) {
  InsAttitude1 m;
  m.time_tag_us = 0x12345;
  m.roll_rad = 90.0 * kRadPerDeg;    // raw 16384 = 0x4000
  m.pitch_rad = -45.0 * kRadPerDeg;  // raw -8192 = 0xE000
  const RawFrame f = encode(m, 9);
  EXPECT_EQ(f.data[1], 0x59);  // tag bits 0..3 in the high nibble, counter 9 in the low
  EXPECT_EQ(f.data[2], 0x34);
  EXPECT_EQ(f.data[3], 0x12);
  EXPECT_EQ(f.data[4], 0x00);
  EXPECT_EQ(f.data[5], 0x40);
  EXPECT_EQ(f.data[6], 0x00);
  EXPECT_EQ(f.data[7], 0xE0);
}

TEST(Codec, RatesAndBiasWorkedBytesAndNegativeValues) {
  InsRates1 r;
  r.p_rad_s = -1.0 * kRadPerDeg;  // raw -128 = 0xFF80
  r.q_rad_s = 10.5 * kRadPerDeg;  // raw 1344 = 0x0540
  const RawFrame f = encode(r, 0);
  EXPECT_EQ(f.data[4], 0x80);
  EXPECT_EQ(f.data[5], 0xFF);
  EXPECT_EQ(f.data[6], 0x40);
  EXPECT_EQ(f.data[7], 0x05);
  TlmBias b;
  b.bx_rad_s = -100.0 * kRadSPerDegH;  // raw -5000 = 0xEC78
  const RawFrame g = encode(b, 0);
  EXPECT_EQ(g.data[2], 0x78);
  EXPECT_EQ(g.data[3], 0xEC);
  TlmBias out;
  ASSERT_EQ(unpack(g.data, out), DecodeStatus::kOk);
  EXPECT_NEAR(out.bx_rad_s / kRadSPerDegH, -100.0, 1e-9);
}

TEST(Codec, ScaledSignalsSaturateAndCountIt) {
  InsRates1 r;
  r.p_rad_s = 300.0 * kRadPerDeg;
  r.q_rad_s = -300.0 * kRadPerDeg;
  std::uint8_t sat = 0;
  const RawFrame f = encode(r, 0, &sat);
  EXPECT_EQ(sat, 2);
  InsRates1 out;
  ASSERT_EQ(unpack(f.data, out), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(out.p_rad_s, (256.0 - kRateDegS) * kRadPerDeg);
  EXPECT_DOUBLE_EQ(out.q_rad_s, -256.0 * kRadPerDeg);

  InsAttitude1 a;
  a.pitch_rad = 100.0 * kRadPerDeg;
  Payload p{};
  EXPECT_EQ(pack(a, p), 1);
  InsAttitude1 back;
  ASSERT_EQ(unpack(p, back), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(back.pitch_rad, 90.0 * kRadPerDeg);

  CmdMode c;
  c.mode_req = 9;  // above the range of ModeReq: clamped to 5 and counted
  c.slew_q_rad_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pack(c, p), 2);
  CmdMode cback;
  ASSERT_EQ(unpack(p, cback), DecodeStatus::kOk);
  EXPECT_EQ(cback.mode_req, 5U);
  EXPECT_EQ(cback.slew_q_rad_s, 0.0);  // not finite: encoded as 0
}

TEST(Codec, FullCircleAnglesWrapInsteadOfSaturating) {
  InsAttitude1 a;
  a.roll_rad = 180.0 * kRadPerDeg;
  Payload p{};
  EXPECT_EQ(pack(a, p), 0);
  InsAttitude1 back;
  ASSERT_EQ(unpack(p, back), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(back.roll_rad, -180.0 * kRadPerDeg);

  InsAttitude2 h;
  for (auto [in_deg, out_deg] : {std::pair{-10.0, 350.0}, {360.0, 0.0}, {725.0, 5.0}}) {
    h.heading_rad = in_deg * kRadPerDeg;
    EXPECT_EQ(pack(h, p), 0);
    InsAttitude2 hb;
    ASSERT_EQ(unpack(p, hb), DecodeStatus::kOk);
    EXPECT_NEAR(hb.heading_rad / kRadPerDeg, out_deg, 0.5 * kBamDeg) << in_deg;
  }
}

TEST(Codec, OutOfRangeRawValuesAreRejectedAndLeaveTheOutputUntouched) {
  InsAttitude1 good;
  good.pitch_rad = 0.25;
  InsAttitude1 out = good;
  Payload p{};
  write_bits(p, 48, 16, 0x7FFF);  // pitch raw 32767 = +180 deg: outside [-90, 90]
  EXPECT_EQ(unpack(p, out), DecodeStatus::kOutOfRange);
  EXPECT_EQ(out.pitch_rad, good.pitch_rad);

  CmdMode mode;
  Payload q{};
  write_bits(q, 12, 4, 6);  // an unknown mode
  EXPECT_EQ(unpack(q, mode), DecodeStatus::kOutOfRange);
  Payload r{};
  write_bits(r, 32, 16, static_cast<std::uint64_t>(12801));  // 100.0078 deg/s > 100
  EXPECT_EQ(unpack(r, mode), DecodeStatus::kOutOfRange);
}

TEST(Codec, TransmitterCountersRunZeroToFourteenPerMessage) {
  HostTransmitter tx;
  InsRates2 r;
  CmdCage c;
  for (int i = 0; i < 31; ++i) {
    EXPECT_EQ(e2e_p11_counter(tx.encode_next(r).data), i % 15);
  }
  EXPECT_EQ(e2e_p11_counter(tx.encode_next(c).data), 0);  // independent counter
}

// ---- GMB_TlmStatus: the health flags (StatusFlags, one struct) keep the DBC's wire format ----

struct StatusFlagCase {
  const char* signal;
  std::uint8_t bit;  ///< DBC start bit
  bool StatusFlags::*flag;
  Payload frame;  ///< counter 0, mode 0, only this flag set: the bytes before StatusFlags
};

// Recorded from the encoder when the flags were separate TlmStatus fields; bytes 1..7 are
// also the hand-computed bit (data[bit / 8] = 1 << bit % 8), byte 0 the E2E CRC.
const StatusFlagCase kStatusFlagCases[] = {
    {"FlagInsSilent", 16, &StatusFlags::ins_silent, {0x4B, 0x00, 0x01, 0, 0, 0, 0, 0}},
    {"FlagInsInvalid", 17, &StatusFlags::ins_invalid, {0x81, 0x00, 0x02, 0, 0, 0, 0, 0}},
    {"FlagDtgFault", 18, &StatusFlags::dtg_fault, {0x08, 0x00, 0x04, 0, 0, 0, 0, 0}},
    {"FlagEncoderFault", 19, &StatusFlags::encoder_fault, {0x07, 0x00, 0x08, 0, 0, 0, 0, 0}},
    {"FlagOverrun", 20, &StatusFlags::overrun, {0x19, 0x00, 0x10, 0, 0, 0, 0, 0}},
    {"FlagCanBusOff", 21, &StatusFlags::can_bus_off, {0x25, 0x00, 0x20, 0, 0, 0, 0, 0}},
    {"FlagTorqueSatAz", 22, &StatusFlags::torque_sat_az, {0x5D, 0x00, 0x40, 0, 0, 0, 0, 0}},
    {"FlagTorqueSatEl", 23, &StatusFlags::torque_sat_el, {0xAD, 0x00, 0x80, 0, 0, 0, 0, 0}},
    {"FlagEstDivergence", 24, &StatusFlags::est_divergence, {0x67, 0x00, 0x00, 0x01, 0, 0, 0, 0}},
    {"FlagCanRxErrors", 25, &StatusFlags::can_rx_errors, {0xD9, 0x00, 0x00, 0x02, 0, 0, 0, 0}},
    {"FlagCmdRejected", 26, &StatusFlags::cmd_rejected, {0xB8, 0x00, 0x00, 0x04, 0, 0, 0, 0}},
    {"FlagEncoderUnreferenced",
     30,
     &StatusFlags::encoder_unreferenced,
     {0x92, 0x00, 0x00, 0x40, 0, 0, 0, 0}},
};

static_assert(std::size(kStatusFlagCases) * sizeof(bool) == sizeof(StatusFlags),
              "a flag was added to StatusFlags: add its signal, fields() entry and case here");

const SignalSpec* find_signal(const char* name) {
  for (const SignalSpec& s : TlmStatus::kSignals) {
    if (std::string_view(s.name) == name) {
      return &s;
    }
  }
  return nullptr;
}

TEST(CodecTlmStatus, NoFlagSetEncodesToTheSameFrameAsBefore) {
  const RawFrame f = encode(TlmStatus{}, 0);
  EXPECT_EQ(f.data, (Payload{0x0D, 0, 0, 0, 0, 0, 0, 0}));
  TlmStatus out;
  out.health.dtg_fault = true;
  ASSERT_EQ(unpack(f.data, out), DecodeStatus::kOk);
  EXPECT_EQ(out.health, StatusFlags{});
}

TEST(CodecTlmStatus, EachFlagAloneEncodesToTheSameFrameAsBeforeAndRoundTrips) {
  for (const StatusFlagCase& c : kStatusFlagCases) {
    SCOPED_TRACE(c.signal);
    const SignalSpec* s = find_signal(c.signal);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->start_bit, c.bit);
    EXPECT_EQ(s->length, 1);

    TlmStatus m{};
    m.health.*c.flag = true;
    const RawFrame f = encode(m, 0);
    EXPECT_EQ(f.id, TlmStatus::kId);
    EXPECT_EQ(f.data, c.frame);
    Payload bits{};  // hand-computed from the start bit, the CRC byte aside
    bits[c.bit / 8] = static_cast<std::uint8_t>(1U << (c.bit % 8));
    EXPECT_TRUE(std::equal(bits.begin() + 1, bits.end(), f.data.begin() + 1));
    EXPECT_TRUE(check_e2e_crc(TlmStatus::kId, f.data));

    TlmStatus out{};
    ASSERT_EQ(unpack(f.data, out), DecodeStatus::kOk);
    StatusFlags expected{};
    expected.*c.flag = true;
    EXPECT_EQ(out.health, expected);
    EXPECT_EQ(out.mode, 0U);
    EXPECT_FALSE(out.aligned || out.hold_active || out.earth_fixed);
  }
}

TEST(CodecTlmStatus, EveryFieldSetEncodesToTheSameFrameAsBefore) {
  TlmStatus m{};
  for (const StatusFlagCase& c : kStatusFlagCases) {
    m.health.*c.flag = true;
  }
  EXPECT_EQ(encode(m, 0).data, (Payload{0x90, 0x00, 0xFF, 0x47, 0, 0, 0, 0}));
  m.mode = 3;
  m.aligned = true;
  m.hold_active = true;
  m.earth_fixed = true;
  m.last_cmd_result = 2;
  m.cmd_reject_count = 0xA5;
  m.uptime_s = 0x12345;
  const RawFrame f = encode(m, 7);
  EXPECT_EQ(f.data, (Payload{0x6A, 0x37, 0xFF, 0x7F, 0x52, 0x5A, 0x34, 0x12}));
  TlmStatus out{};
  ASSERT_EQ(unpack(f.data, out), DecodeStatus::kOk);
  EXPECT_EQ(out.health, m.health);
  EXPECT_EQ(out.mode, 3U);
  EXPECT_TRUE(out.aligned && out.hold_active && out.earth_fixed);
  EXPECT_EQ(out.last_cmd_result, 2U);
  EXPECT_EQ(out.cmd_reject_count, 0xA5U);
  EXPECT_EQ(out.uptime_s, 0x12345U);
}

}  // namespace
}  // namespace gimbal::drivers::can
