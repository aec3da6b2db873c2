#include "gimbal/drivers/can/signal.hpp"

#include <cmath>

namespace gimbal::drivers::can {
namespace {

std::uint64_t mask_of(std::uint8_t length) {
  return length >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << length) - 1U);
}

std::uint64_t word_of(const Payload& p) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    w |= static_cast<std::uint64_t>(p[i]) << (8U * i);
  }
  return w;
}

// Raw integer range of the signal's bit field.
double raw_min(const SignalSpec& s) { return s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0; }
double raw_max(const SignalSpec& s) {
  return s.is_signed ? std::ldexp(1.0, s.length - 1) - 1.0 : std::ldexp(1.0, s.length) - 1.0;
}

std::uint64_t to_field(const SignalSpec& s, std::int64_t raw) {
  return static_cast<std::uint64_t>(raw) & mask_of(s.length);
}

}  // namespace

std::uint64_t read_bits(const Payload& p, std::uint8_t start_bit, std::uint8_t length) {
  return (word_of(p) >> start_bit) & mask_of(length);
}

void write_bits(Payload& p, std::uint8_t start_bit, std::uint8_t length, std::uint64_t raw) {
  const std::uint64_t m = mask_of(length) << start_bit;
  const std::uint64_t w = (word_of(p) & ~m) | ((raw << start_bit) & m);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = static_cast<std::uint8_t>((w >> (8U * i)) & 0xFFU);
  }
}

std::uint64_t si_to_raw(const SignalSpec& s, double si, bool& saturated) {
  saturated = false;
  double phys = si / s.si_per_unit;
  if (!std::isfinite(phys)) {
    saturated = true;
    phys = s.min > 0.0 ? s.min : (s.max < 0.0 ? s.max : 0.0);
  }
  if (s.kind == SignalKind::kAngle) {
    // 2^length LSB is one full turn: reduce modulo a turn in the raw domain.
    const double turn = std::ldexp(1.0, s.length);
    double r = std::nearbyint((phys - s.offset) / s.factor);
    r = std::fmod(r, turn);
    if (r < 0.0) {
      r += turn;
    }
    return static_cast<std::uint64_t>(r) & mask_of(s.length);
  }
  if (phys < s.min) {
    phys = s.min;
    saturated = true;
  } else if (phys > s.max) {
    phys = s.max;
    saturated = true;
  }
  double r = std::nearbyint((phys - s.offset) / s.factor);
  // Rounding may step one LSB past a limit that is not a multiple of the factor.
  const double lo = std::fmax(raw_min(s), std::ceil((s.min - s.offset) / s.factor - 1e-9));
  const double hi = std::fmin(raw_max(s), std::floor((s.max - s.offset) / s.factor + 1e-9));
  r = std::fmin(std::fmax(r, lo), hi);
  return to_field(s, static_cast<std::int64_t>(r));
}

double raw_to_si(const SignalSpec& s, std::uint64_t raw, bool& in_range) {
  std::int64_t v = 0;
  if (s.is_signed && s.length < 64 && ((raw >> (s.length - 1U)) & 1U) != 0) {
    v = static_cast<std::int64_t>(raw | ~mask_of(s.length));
  } else {
    v = static_cast<std::int64_t>(raw);
  }
  const double phys = static_cast<double>(v) * s.factor + s.offset;
  const double tol = 1e-6 * s.factor;
  in_range = phys >= s.min - tol && phys <= s.max + tol;
  return phys * s.si_per_unit;
}

std::uint64_t int_to_raw(const SignalSpec& s, std::uint64_t value, bool& saturated) {
  const auto lo = static_cast<std::uint64_t>(s.min);
  const auto hi = static_cast<std::uint64_t>(s.max);
  saturated = value < lo || value > hi;
  return value < lo ? lo : (value > hi ? hi : value);
}

}  // namespace gimbal::drivers::can
