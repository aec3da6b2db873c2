#include "gimbal/firmware/estimation/bias_record.hpp"

#include <bit>
#include <cmath>

namespace gimbal::fw {

namespace {

void put_f64(std::array<std::uint8_t, kBiasRecordBytes>& out, std::size_t at, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (std::size_t i = 0; i < 8; ++i) {
    out[at + i] = static_cast<std::uint8_t>(bits >> (8U * i));
  }
}

double get_f64(std::span<const std::uint8_t> in, std::size_t at) {
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    bits |= static_cast<std::uint64_t>(in[at + i]) << (8U * i);
  }
  return std::bit_cast<double>(bits);
}

}  // namespace

std::array<std::uint8_t, kBiasRecordBytes> encode_bias_record(const est::SavedBias& saved) {
  std::array<std::uint8_t, kBiasRecordBytes> out{};
  for (int i = 0; i < 3; ++i) {
    put_f64(out, 8U * static_cast<std::size_t>(i), saved.bias_rad_s(i));
    put_f64(out, 24U + 8U * static_cast<std::size_t>(i), saved.sigma_rad_s(i));
  }
  put_f64(out, 48, saved.temperature_c);
  put_f64(out, 56, saved.time_s);
  return out;
}

std::optional<est::SavedBias> decode_bias_record(std::span<const std::uint8_t> in) {
  if (in.size() != kBiasRecordBytes) {
    return std::nullopt;
  }
  est::SavedBias s;
  for (int i = 0; i < 3; ++i) {
    s.bias_rad_s(i) = get_f64(in, 8U * static_cast<std::size_t>(i));
    s.sigma_rad_s(i) = get_f64(in, 24U + 8U * static_cast<std::size_t>(i));
  }
  s.temperature_c = get_f64(in, 48);
  s.time_s = get_f64(in, 56);
  const bool ok = s.bias_rad_s.allFinite() && s.sigma_rad_s.allFinite() &&
                  (s.bias_rad_s.array().abs() <= kMaxSavedBias_rad_s).all() &&
                  (s.sigma_rad_s.array() > 0.0).all() && std::isfinite(s.temperature_c) &&
                  std::isfinite(s.time_s);
  if (!ok) {
    return std::nullopt;
  }
  return s;
}

}  // namespace gimbal::fw
