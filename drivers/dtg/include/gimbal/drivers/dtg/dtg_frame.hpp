// The DTG SPI frame (docs/protocols/dtg-spi.md): pure encode/decode, CRC and unit conversion.
//
// Every transaction is kFrameBytes long in both directions. MOSI carries a command frame
// (command, register, 16-bit value, CRC over those four bytes, zero padding); MISO carries a
// data frame (status, sample counter, two angle increments, temperature, the reply to the
// previous command, CRC over bytes 0..17). All multi-byte fields are big-endian (MSB first).
//
// This header needs neither <expected> nor the hal: it is what the fuzz target links, and it
// builds with clang 14 and with -fno-exceptions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "gimbal/estimator/units.hpp"

namespace gimbal::drivers::dtg {

inline constexpr std::size_t kFrameBytes = 20;
inline constexpr std::size_t kCommandBytes = 4;    ///< cmd, reg, value (the CRC follows)
inline constexpr std::size_t kDataCrcOffset = 18;  ///< CRC of the data frame at bytes 18..19

/// Scale factors (the spec justifies them).
inline constexpr double kDthetaRadPerLsb = 1.0e-9;
inline constexpr double kTemperatureCPerLsb = 1.0 / 128.0;

/// SPI requirements of the device.
inline constexpr std::uint8_t kSpiMode = 3;
inline constexpr std::uint32_t kSpiClockMinHz = 1'000'000;
inline constexpr std::uint32_t kSpiClockMaxHz = 8'000'000;

/// Command bytes. 0x00 and 0xFF are never valid commands.
enum class Cmd : std::uint8_t {
  kNop = 0x3C,       ///< read the latest sample, no other effect
  kReadReg = 0x52,   ///< reply carries the register's value
  kWriteReg = 0x57,  ///< reply carries the register's value after the write
  kReset = 0x5E,     ///< software reset; value must be kResetKey
};
inline constexpr std::uint16_t kResetKey = 0xA5C3;

/// Register addresses and fixed values.
enum class Reg : std::uint8_t {
  kWhoAmI = 0x00,  ///< read-only, kWhoAmIValue
  kOdr = 0x01,     ///< output data rate code (Odr)
  kFilter = 0x02,  ///< anti-alias filter bandwidth code (Filter)
  kCtrl = 0x03,    ///< kCtrlRun, kCtrlSelfTest
};
inline constexpr std::uint16_t kWhoAmIValue = 0xD761;
inline constexpr std::uint16_t kCtrlRun = 0x0001;
inline constexpr std::uint16_t kCtrlSelfTest = 0x0002;

enum class Odr : std::uint8_t { k500Hz = 0, k1000Hz = 1, k2000Hz = 2, k4000Hz = 3 };
enum class Filter : std::uint8_t { k125Hz = 0, k250Hz = 1, k500Hz = 2, k1000Hz = 3 };

/// Sample period of an output data rate, in ns (exact for all four codes).
[[nodiscard]] constexpr std::uint64_t odr_period_ns(Odr odr) {
  return 2'000'000ULL >> static_cast<unsigned>(odr);
}
[[nodiscard]] constexpr std::uint32_t filter_bandwidth_hz(Filter f) {
  return 125U << static_cast<unsigned>(f);
}
/// The output data rate whose period is period_ns, if any (writes it to out).
[[nodiscard]] constexpr bool odr_for_period_ns(std::uint64_t period_ns, Odr& out) {
  for (Odr o : {Odr::k500Hz, Odr::k1000Hz, Odr::k2000Hz, Odr::k4000Hz}) {
    if (odr_period_ns(o) == period_ns) {
      out = o;
      return true;
    }
  }
  return false;
}
/// The highest output data rate whose sample period is a whole multiple of inner_period_ns
/// (a loop at that period reads every sample, every period / inner_period ticks), if any.
[[nodiscard]] constexpr bool highest_odr_for_inner_period_ns(std::uint64_t inner_period_ns,
                                                             Odr& out) {
  if (inner_period_ns == 0) {
    return false;
  }
  for (Odr o : {Odr::k4000Hz, Odr::k2000Hz, Odr::k1000Hz, Odr::k500Hz}) {
    if (odr_period_ns(o) >= inner_period_ns && odr_period_ns(o) % inner_period_ns == 0) {
      out = o;
      return true;
    }
  }
  return false;
}
/// The widest anti-alias filter the device accepts at an ODR (bandwidth <= ODR / 4).
[[nodiscard]] constexpr Filter widest_filter_for(Odr odr) {
  const std::uint64_t odr_hz = est::units::kNsPerS / odr_period_ns(odr);
  Filter best = Filter::k125Hz;
  for (Filter f : {Filter::k125Hz, Filter::k250Hz, Filter::k500Hz, Filter::k1000Hz}) {
    if (4ULL * filter_bandwidth_hz(f) <= odr_hz) {
      best = f;
    }
  }
  return best;
}

/// Status word bits. Bits 12..15 always read kStatusMarker.
namespace status {
inline constexpr std::uint16_t kDataValid = 1U << 0U;
inline constexpr std::uint16_t kSelfTestActive = 1U << 1U;
inline constexpr std::uint16_t kSelfTestFail = 1U << 2U;
inline constexpr std::uint16_t kOverRangeY = 1U << 3U;
inline constexpr std::uint16_t kOverRangeZ = 1U << 4U;
inline constexpr std::uint16_t kTemperatureFault = 1U << 5U;
inline constexpr std::uint16_t kConfigMismatch = 1U << 6U;
inline constexpr std::uint16_t kCommandError = 1U << 7U;
inline constexpr std::uint16_t kRunning = 1U << 8U;
inline constexpr std::uint16_t kMarkerMask = 0xF000;
inline constexpr std::uint16_t kMarker = 0xA000;
/// Bits that make a sample unusable.
inline constexpr std::uint16_t kSampleErrors =
    kSelfTestFail | kOverRangeY | kOverRangeZ | kTemperatureFault | kConfigMismatch;
}  // namespace status

struct Command {
  Cmd cmd = Cmd::kNop;
  std::uint8_t reg = 0;
  std::uint16_t value = 0;
  bool operator==(const Command&) const = default;
};

/// The fields of a MISO data frame, raw (LSB units).
struct DataFrame {
  std::uint16_t status = 0;
  std::uint16_t counter = 0;
  std::int32_t dtheta_y_lsb = 0;
  std::int32_t dtheta_z_lsb = 0;
  std::int16_t temperature_lsb = 0;
  std::uint8_t reply_cmd = 0;
  std::uint8_t reply_reg = 0;
  std::uint16_t reply_value = 0;
  bool operator==(const DataFrame&) const = default;
};

/// Outcome of checking a received frame, in the order the checks run.
enum class FrameCheck : std::uint8_t {
  kOk,
  kAllZero,    ///< every byte 0x00 (MISO stuck low, device unpowered)
  kAllOne,     ///< every byte 0xFF (MISO floating high, no device)
  kBadCrc,     ///< CRC mismatch
  kBadMarker,  ///< CRC right but status bits 12..15 are not kStatusMarker
};

/// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
/// Check value: crc16("123456789") = 0x29B1.
[[nodiscard]] std::uint16_t crc16(std::span<const std::uint8_t> bytes);

/// Command frame: bytes 0..3 command, 4..5 CRC of 0..3, 6..19 zero.
void encode_command(const Command& command, std::span<std::uint8_t, kFrameBytes> out);

struct DecodedCommand {
  FrameCheck check = FrameCheck::kOk;  ///< kOk, kAllZero, kAllOne or kBadCrc
  Command command{};                   ///< meaningful only when check == kOk
};
/// The device side: check and decode a command frame (the padding is ignored).
[[nodiscard]] DecodedCommand decode_command(std::span<const std::uint8_t, kFrameBytes> in);

/// Data frame: fills bytes 0..17 from the fields and 18..19 with their CRC.
void encode_data_frame(const DataFrame& frame, std::span<std::uint8_t, kFrameBytes> out);

/// Runs the checks of FrameCheck on a data frame.
[[nodiscard]] FrameCheck check_data_frame(std::span<const std::uint8_t, kFrameBytes> in);

/// Field extraction only (no checks): call check_data_frame() first.
[[nodiscard]] DataFrame decode_data_frame(std::span<const std::uint8_t, kFrameBytes> in);

/// Unit conversions. The *_lsb functions round to nearest and saturate at the type's range.
[[nodiscard]] double dtheta_rad(std::int32_t lsb);
[[nodiscard]] std::int32_t dtheta_lsb(double rad);
[[nodiscard]] double temperature_c(std::int16_t lsb);
[[nodiscard]] std::int16_t temperature_lsb(double celsius);

/// Counter step from prev to next modulo 2^16: 0 repeated, 1 next, k > 1 means k - 1 samples
/// were skipped. 0xFFFF -> 0x0000 is a step of 1.
[[nodiscard]] constexpr std::uint16_t counter_step(std::uint16_t prev, std::uint16_t next) {
  return static_cast<std::uint16_t>(next - prev);
}

}  // namespace gimbal::drivers::dtg
