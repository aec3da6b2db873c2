#include "gimbal/drivers/dtg/dtg_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gimbal::drivers::dtg {

namespace {

void put_u16(std::span<std::uint8_t, kFrameBytes> out, std::size_t at, std::uint16_t v) {
  out[at] = static_cast<std::uint8_t>(v >> 8U);
  out[at + 1] = static_cast<std::uint8_t>(v & 0xFFU);
}

void put_u32(std::span<std::uint8_t, kFrameBytes> out, std::size_t at, std::uint32_t v) {
  put_u16(out, at, static_cast<std::uint16_t>(v >> 16U));
  put_u16(out, at + 2, static_cast<std::uint16_t>(v & 0xFFFFU));
}

std::uint16_t get_u16(std::span<const std::uint8_t, kFrameBytes> in, std::size_t at) {
  return static_cast<std::uint16_t>((static_cast<unsigned>(in[at]) << 8U) | in[at + 1]);
}

std::uint32_t get_u32(std::span<const std::uint8_t, kFrameBytes> in, std::size_t at) {
  return (static_cast<std::uint32_t>(get_u16(in, at)) << 16U) | get_u16(in, at + 2);
}

// Two's complement reinterpretation, defined for every bit pattern (C++20).
std::int32_t as_i32(std::uint32_t v) { return static_cast<std::int32_t>(v); }
std::int16_t as_i16(std::uint16_t v) { return static_cast<std::int16_t>(v); }

bool all_equal(std::span<const std::uint8_t> bytes, std::uint8_t value) {
  return std::ranges::all_of(bytes, [value](std::uint8_t b) { return b == value; });
}

template <typename Int>
Int round_saturate(double x) {
  constexpr auto lo = static_cast<double>(std::numeric_limits<Int>::min());
  constexpr auto hi = static_cast<double>(std::numeric_limits<Int>::max());
  if (std::isnan(x)) {
    return 0;
  }
  const double r = std::round(x);
  if (r <= lo) {
    return std::numeric_limits<Int>::min();
  }
  if (r >= hi) {
    return std::numeric_limits<Int>::max();
  }
  return static_cast<Int>(r);
}

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes) {
  unsigned crc = 0xFFFFU;  // bitwise, MSB first; 16 bits kept by the mask
  for (std::uint8_t b : bytes) {
    crc ^= static_cast<unsigned>(b) << 8U;
    for (int i = 0; i < 8; ++i) {
      crc = (crc & 0x8000U) != 0U ? ((crc << 1U) ^ 0x1021U) : (crc << 1U);
      crc &= 0xFFFFU;
    }
  }
  return static_cast<std::uint16_t>(crc);
}

void encode_command(const Command& command, std::span<std::uint8_t, kFrameBytes> out) {
  for (std::uint8_t& b : out) {
    b = 0;
  }
  out[0] = static_cast<std::uint8_t>(command.cmd);
  out[1] = command.reg;
  put_u16(out, 2, command.value);
  put_u16(out, kCommandBytes, crc16(out.first<kCommandBytes>()));
}

DecodedCommand decode_command(std::span<const std::uint8_t, kFrameBytes> in) {
  DecodedCommand d;
  if (all_equal(in, 0x00)) {
    d.check = FrameCheck::kAllZero;
  } else if (all_equal(in, 0xFF)) {
    d.check = FrameCheck::kAllOne;
  } else if (crc16(in.first<kCommandBytes>()) != get_u16(in, kCommandBytes)) {
    d.check = FrameCheck::kBadCrc;
  } else {
    d.command = Command{static_cast<Cmd>(in[0]), in[1], get_u16(in, 2)};
  }
  return d;
}

void encode_data_frame(const DataFrame& f, std::span<std::uint8_t, kFrameBytes> out) {
  put_u16(out, 0, f.status);
  put_u16(out, 2, f.counter);
  put_u32(out, 4, static_cast<std::uint32_t>(f.dtheta_y_lsb));
  put_u32(out, 8, static_cast<std::uint32_t>(f.dtheta_z_lsb));
  put_u16(out, 12, static_cast<std::uint16_t>(f.temperature_lsb));
  out[14] = f.reply_cmd;
  out[15] = f.reply_reg;
  put_u16(out, 16, f.reply_value);
  put_u16(out, kDataCrcOffset, crc16(out.first<kDataCrcOffset>()));
}

FrameCheck check_data_frame(std::span<const std::uint8_t, kFrameBytes> in) {
  if (all_equal(in, 0x00)) {
    return FrameCheck::kAllZero;
  }
  if (all_equal(in, 0xFF)) {
    return FrameCheck::kAllOne;
  }
  if (crc16(in.first<kDataCrcOffset>()) != get_u16(in, kDataCrcOffset)) {
    return FrameCheck::kBadCrc;
  }
  if ((get_u16(in, 0) & status::kMarkerMask) != status::kMarker) {
    return FrameCheck::kBadMarker;
  }
  return FrameCheck::kOk;
}

DataFrame decode_data_frame(std::span<const std::uint8_t, kFrameBytes> in) {
  DataFrame f;
  f.status = get_u16(in, 0);
  f.counter = get_u16(in, 2);
  f.dtheta_y_lsb = as_i32(get_u32(in, 4));
  f.dtheta_z_lsb = as_i32(get_u32(in, 8));
  f.temperature_lsb = as_i16(get_u16(in, 12));
  f.reply_cmd = in[14];
  f.reply_reg = in[15];
  f.reply_value = get_u16(in, 16);
  return f;
}

double dtheta_rad(std::int32_t lsb) { return static_cast<double>(lsb) * kDthetaRadPerLsb; }

std::int32_t dtheta_lsb(double rad) { return round_saturate<std::int32_t>(rad / kDthetaRadPerLsb); }

double temperature_c(std::int16_t lsb) { return static_cast<double>(lsb) * kTemperatureCPerLsb; }

std::int16_t temperature_lsb(double celsius) {
  return round_saturate<std::int16_t>(celsius / kTemperatureCPerLsb);
}

}  // namespace gimbal::drivers::dtg
