// One DBC signal: where its bits sit in a classic 8-byte payload and how raw maps to physical.
//
// Byte order is Intel (little-endian, DBC "@1"): the payload is read as one 64-bit
// little-endian word and a signal occupies bits [start_bit, start_bit + length) of it.
// Physical (DBC unit) = raw * factor + offset. The message structs hold SI values
// (rad, rad/s, s): SI = physical * si_per_unit.
//
// Kinds:
// - kScaled: encoding saturates at [min, max] (counted); decoding rejects a raw value whose
//   physical value lies outside [min, max].
// - kAngle: a full-circle angle (2^length * factor = 360 deg): encoding wraps, never saturates.
// - kInteger: raw integer (factor 1, offset 0), clamped to [min, max] when encoding.
// - kFlag: one bit.
// Pure, header-light: no <expected>, no hal, so the fuzz build (clang 14) compiles it.
#pragma once

#include <array>
#include <cstdint>

namespace gimbal::drivers::can {

using Payload = std::array<std::uint8_t, 8>;

enum class SignalKind : std::uint8_t { kScaled, kAngle, kInteger, kFlag };

struct SignalSpec {
  const char* name;  ///< the DBC signal name
  std::uint8_t start_bit;
  std::uint8_t length;
  bool is_signed;
  double factor;
  double offset;
  double min;  ///< physical, DBC unit
  double max;
  double si_per_unit;  ///< SI value = physical * si_per_unit (1 for integers and flags)
  SignalKind kind;
};

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kRadSPerDegH = kPi / 180.0 / 3600.0;
inline constexpr double kSPerUs = 1e-6;

/// Binary angle: 360 deg over 2^16 (0.0054931640625 deg, 9.59e-5 rad).
inline constexpr double kBamDeg = 360.0 / 65536.0;
/// Rate resolution: 1/128 deg/s.
inline constexpr double kRateDegS = 1.0 / 128.0;

[[nodiscard]] std::uint64_t read_bits(const Payload& p, std::uint8_t start_bit,
                                      std::uint8_t length);
void write_bits(Payload& p, std::uint8_t start_bit, std::uint8_t length, std::uint64_t raw);

/// Raw bits of `si` (SI unit) for the signal; sets `saturated` when it had to clamp (or the
/// value was not finite, which encodes as the physical value nearest 0 within range).
[[nodiscard]] std::uint64_t si_to_raw(const SignalSpec& s, double si, bool& saturated);
/// SI value of the raw bits; `in_range` false when the physical value is outside [min, max].
[[nodiscard]] double raw_to_si(const SignalSpec& s, std::uint64_t raw, bool& in_range);
/// Integer signals: clamps to [min, max].
[[nodiscard]] std::uint64_t int_to_raw(const SignalSpec& s, std::uint64_t value, bool& saturated);

}  // namespace gimbal::drivers::can
