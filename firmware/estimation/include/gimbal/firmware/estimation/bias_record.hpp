// The bias store's record (docs/firmware/store.md, "The bias store"): what a run keeps for the
// next power-on, as the payload of a store record (fw::ParamStore). Little-endian IEEE-754
// binary64 and u32:
//
//    0  f64[3]  bias_rad_s     the warm start (est::SavedBias): x, y, z of the m axes
//   24  f64[3]  sigma_rad_s    the filter's 1-sigma of each
//   48  f64     temperature_c  the DTG's when saved
//   56  f64     time_s         Unix time when saved (hal::WallClock)
//   64  64 x { u32 count, f64 bias_y_rad_s, f64 bias_z_rad_s }
//                              the DTG temperature model's bins (temperature_model.hpp)
//
// The record's schema-version field is kBiasRecordVersion (2). A version-1 record (the first
// 64 bytes only, before the temperature model) is read as one with empty bins: a migration,
// not a refusal. A payload of another length, a value that is not finite, a sigma that is not
// > 0, a bias beyond kMaxSavedBias_rad_s or a bin count above TemperatureModel::kMaxBinCount is
// refused: the firmware then starts cold with no model. Portable, pure.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "gimbal/estimator/warm_start.hpp"
#include "gimbal/firmware/estimation/temperature_model.hpp"

namespace gimbal::fw {

inline constexpr std::uint16_t kBiasRecordV1 = 1;  ///< the warm start only
inline constexpr std::uint16_t kBiasRecordVersion = 2;
inline constexpr std::size_t kBiasRecordV1Bytes = 64;
inline constexpr std::size_t kTemperatureBinBytes = 20;
inline constexpr std::size_t kBiasRecordBytes =
    kBiasRecordV1Bytes + TemperatureModel::kBins * kTemperatureBinBytes;  // 1 344
/// The largest bias a record may hold (rad/s, 10 deg/s): beyond it, not a gyro bias.
inline constexpr double kMaxSavedBias_rad_s = 0.1745;

struct BiasRecord {
  est::SavedBias saved{};
  TemperatureModel::Bins bins{};
};

/// Into out (a task's buffer: nothing of the record's size on the stack).
void encode_bias_record(const est::SavedBias& saved, const TemperatureModel::Bins& bins,
                        std::span<std::uint8_t, kBiasRecordBytes> out);
[[nodiscard]] std::array<std::uint8_t, kBiasRecordBytes> encode_bias_record(const BiasRecord& r);
/// The record of a payload with the store's schema-version field `version`.
[[nodiscard]] std::optional<BiasRecord> decode_bias_record(std::uint16_t version,
                                                           std::span<const std::uint8_t> in);

}  // namespace gimbal::fw
