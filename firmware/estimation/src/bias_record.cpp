#include "gimbal/firmware/estimation/bias_record.hpp"

#include <bit>
#include <cmath>

#include "gimbal/hal/little_endian.hpp"

namespace gimbal::fw {

namespace {

using Bytes = std::span<std::uint8_t, kBiasRecordBytes>;

using hal::get_le;
using hal::put_le;

void put_f64(Bytes out, std::size_t at, double v) {
  put_le(out, at, std::bit_cast<std::uint64_t>(v), 8);
}

double get_f64(std::span<const std::uint8_t> in, std::size_t at) {
  return std::bit_cast<double>(get_le(in, at, 8));
}

bool a_bias(double b) { return std::isfinite(b) && std::abs(b) <= kMaxSavedBias_rad_s; }

}  // namespace

void encode_bias_record(const est::SavedBias& s, const TemperatureModel::Bins& bins,
                        std::span<std::uint8_t, kBiasRecordBytes> out) {
  for (int i = 0; i < 3; ++i) {
    put_f64(out, 8U * static_cast<std::size_t>(i), s.bias_rad_s(i));
    put_f64(out, 24U + 8U * static_cast<std::size_t>(i), s.sigma_rad_s(i));
  }
  put_f64(out, 48, s.temperature_c);
  put_f64(out, 56, s.time_s);
  for (std::size_t k = 0; k < TemperatureModel::kBins; ++k) {
    const std::size_t at = kBiasRecordV1Bytes + k * kTemperatureBinBytes;
    put_le(out, at, bins[k].count, 4);
    put_f64(out, at + 4, bins[k].bias_y_rad_s);
    put_f64(out, at + 12, bins[k].bias_z_rad_s);
  }
}

std::array<std::uint8_t, kBiasRecordBytes> encode_bias_record(const BiasRecord& r) {
  std::array<std::uint8_t, kBiasRecordBytes> out{};
  encode_bias_record(r.saved, r.bins, out);
  return out;
}

std::optional<BiasRecord> decode_bias_record(std::uint16_t version,
                                             std::span<const std::uint8_t> in) {
  const bool v1 = version == kBiasRecordV1 && in.size() == kBiasRecordV1Bytes;
  const bool v2 = version == kBiasRecordVersion && in.size() == kBiasRecordBytes;
  if (!v1 && !v2) {
    return std::nullopt;
  }
  BiasRecord r;
  est::SavedBias& s = r.saved;
  for (int i = 0; i < 3; ++i) {
    s.bias_rad_s(i) = get_f64(in, 8U * static_cast<std::size_t>(i));
    s.sigma_rad_s(i) = get_f64(in, 24U + 8U * static_cast<std::size_t>(i));
  }
  s.temperature_c = get_f64(in, 48);
  s.time_s = get_f64(in, 56);
  bool ok = a_bias(s.bias_rad_s.x()) && a_bias(s.bias_rad_s.y()) && a_bias(s.bias_rad_s.z()) &&
            s.sigma_rad_s.allFinite() && (s.sigma_rad_s.array() > 0.0).all() &&
            std::isfinite(s.temperature_c) && std::isfinite(s.time_s);
  for (std::size_t k = 0; v2 && k < TemperatureModel::kBins; ++k) {
    const std::size_t at = kBiasRecordV1Bytes + k * kTemperatureBinBytes;
    TemperatureBin& b = r.bins[k];
    b.count = static_cast<std::uint32_t>(get_le(in, at, 4));
    b.bias_y_rad_s = get_f64(in, at + 4);
    b.bias_z_rad_s = get_f64(in, at + 12);
    ok = ok && b.count <= TemperatureModel::kMaxBinCount && a_bias(b.bias_y_rad_s) &&
         a_bias(b.bias_z_rad_s);
  }
  if (!ok) {
    return std::nullopt;
  }
  return r;
}

}  // namespace gimbal::fw
