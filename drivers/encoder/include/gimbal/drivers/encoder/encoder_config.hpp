// Configuration of one incremental encoder (A, B, optional index) and of the three-encoder
// driver. Units in the names; validate() checks the ranges (docs/drivers/encoder.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "gimbal/hal/status.hpp"

namespace gimbal::drivers::encoder {

struct EncoderConfig {
  std::uint8_t line_a = 0;  ///< line numbers within the hal::GpioEdgeSource
  std::uint8_t line_b = 1;
  std::uint8_t line_index = 2;  ///< ignored when has_index is false
  bool has_index = true;
  std::uint32_t lines_per_rev = 10000;  ///< disk lines; counts per revolution = 4 x lines
  std::int8_t direction = 1;            ///< +1: A leading B is increasing angle; -1: reversed
  double offset_rad = 0.0;  ///< angle of the index cell's lower boundary (no index: start cell)
  double max_speed_rad_s = 4.0 * std::numbers::pi;  ///< above it a poll's edges are a storm
  std::uint32_t storm_margin_edges = 16;  ///< edges allowed on top of max speed x poll window
  std::uint32_t glitch_filter_ns = 1000;  ///< an edge and its return on one line within it: dropped
  std::uint32_t simultaneous_ns = 1000;   ///< A and B edges within it: both lines changed at once
  std::int8_t index_ab_state = -1;        ///< AB state the index is gated to (0..3); -1: any state
  std::uint32_t index_tolerance_counts = 0;  ///< accepted index error before a mismatch
  bool reindex_on_mismatch = true;  ///< a mismatching index re-latches the count (see docs)
  std::uint64_t standstill_timeout_ns = 50'000'000;  ///< no edge for this long: rate 0

  [[nodiscard]] std::uint32_t counts_per_rev() const { return 4U * lines_per_rev; }
  /// A/B edges per second at max_speed_rad_s.
  [[nodiscard]] double max_edges_per_s() const {
    return max_speed_rad_s / (2.0 * std::numbers::pi) * static_cast<double>(counts_per_rev());
  }
};

inline constexpr std::size_t kEncoderCount = 3;
/// Order of the encoders in EncoderDriverConfig and in the driver's readings.
enum class Joint : std::uint8_t { kBase = 0, kAzimuth = 1, kElevation = 2 };

struct EncoderDriverConfig {
  /// psi_t (revolving base), psi_m (azimuth), theta_m (elevation), all on one edge source.
  std::array<EncoderConfig, kEncoderCount> encoders = {
      EncoderConfig{.line_a = 0, .line_b = 1, .line_index = 2},
      EncoderConfig{.line_a = 3, .line_b = 4, .line_index = 5},
      EncoderConfig{.line_a = 6, .line_b = 7, .line_index = 8}};
  std::uint32_t max_events_per_poll = 4096;       ///< bounds one poll's work; the rest waits
  std::uint32_t max_consecutive_read_errors = 3;  ///< then the driver re-initializes itself
};

/// kInvalidArgument when a value is out of range (lines_per_rev 0 or above 2^29, direction not
/// +-1, non-finite offset, speed <= 0, glitch or simultaneous windows not below half the edge
/// period at max speed, index_ab_state outside -1..3).
[[nodiscard]] hal::Status validate(const EncoderConfig& config);
/// Each encoder valid, every line below line_count and used once.
[[nodiscard]] hal::Status validate(const EncoderDriverConfig& config, std::uint8_t line_count);

}  // namespace gimbal::drivers::encoder
