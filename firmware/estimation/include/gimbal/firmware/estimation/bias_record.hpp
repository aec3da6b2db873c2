// The bias warm start's saved record (docs/firmware/store.md, "The bias store"): what a run
// keeps of its converged bias estimate for the next power-on (est::SavedBias), as the payload of
// a store record (fw::ParamStore) in the bias store. Little-endian IEEE-754 binary64:
//
//    0  f64[3]  bias_rad_s   x, y, z of the m axes (x: the INS side of eq. 4; y, z: the DTG)
//   24  f64[3]  sigma_rad_s  the filter's 1-sigma of each
//   48  f64     temperature_c  the DTG's when saved
//   56  f64     time_s         Unix time when saved (hal::WallClock)
//
// The record's schema-version field is kBiasRecordVersion. A payload of another length, a
// value that is not finite, a sigma that is not > 0 or a bias beyond kMaxSavedBias_rad_s is
// refused: the firmware then starts cold. Portable, pure.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "gimbal/estimator/warm_start.hpp"

namespace gimbal::fw {

inline constexpr std::uint16_t kBiasRecordVersion = 1;
inline constexpr std::size_t kBiasRecordBytes = 64;
/// The largest bias a record may hold (rad/s, 10 deg/s): beyond it, not a gyro bias.
inline constexpr double kMaxSavedBias_rad_s = 0.1745;

[[nodiscard]] std::array<std::uint8_t, kBiasRecordBytes> encode_bias_record(
    const est::SavedBias& saved);
[[nodiscard]] std::optional<est::SavedBias> decode_bias_record(std::span<const std::uint8_t> in);

}  // namespace gimbal::fw
