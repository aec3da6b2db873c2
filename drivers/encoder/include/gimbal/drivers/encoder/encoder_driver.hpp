// The three joint encoders (revolving base psi_t, azimuth psi_m, elevation theta_m) on one
// hal::GpioEdgeSource: lines A, B and index of each encoder from EncoderDriverConfig.
//
// A non-blocking state machine: init() (validate the config against the source, drain stale
// events, read the line levels) -> poll() in the loop. poll(now_ns) drains at most
// max_events_per_poll events, feeds each encoder its edges, checks for storms and lost events
// and updates every reading. After max_consecutive_read_errors failed reads it re-initializes
// by itself on the next poll (the encoders are then marked faulty until their next index).
//
// Reading semantics (docs/drivers/encoder.md):
// - valid: initialized, this poll's reads succeeded, no storm in this poll, the poll drained
//   the source (not behind), and (with an index) the index has been seen. angle_rad is then
//   absolute.
// - behind: the poll stopped at max_events_per_poll, so edges may still be queued (after a
//   stall of the loop, say): the counts lag the shafts until a poll drains the queue. Nothing
//   is lost (the count stays referenced); the reading is just not valid until then.
// - fault_since_index: a count may have been lost or invented since the last index that
//   confirmed the count (illegal transition, storm, source overflow, restart). Cleared by the
//   next consistent (or re-latched) index; without index by clear_fault().
// - referenced: the count is known exactly (QuadratureChannel::referenced(): no uncertainty
//   since the last reference and, with an index, the index seen); uncertainty_counts says by
//   how much it may be off otherwise (kCountLost: unknown). A valid reading that is not
//   referenced is a measured angle with an unknown offset: the firmware does not align on it.
// - storm: this poll held more edges than the encoder's max speed allows over the poll window
//   (plus storm_margin_edges). The edges are still decoded (a real overspeed keeps its count;
//   noise mostly cancels), the storm is counted and the reading is not valid for this poll.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "gimbal/drivers/encoder/encoder_config.hpp"
#include "gimbal/drivers/encoder/quadrature_channel.hpp"
#include "gimbal/hal/gpio_edges.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::drivers::encoder {

struct EncoderReading {
  double angle_rad = 0.0;  ///< [-pi, pi), centre of the count cell
  /// The same angle continuous over revolutions (from the running count, never wrapped).
  double continuous_angle_rad = 0.0;
  double rate_rad_s = 0.0;
  std::uint32_t count = 0;  ///< within the revolution, [0, counts_per_rev)
  bool index_seen = false;
  bool valid = false;
  bool storm = false;
  bool behind = false;  ///< edges left queued by this poll: the count lags the shaft
  bool fault_since_index = false;
  bool referenced = false;
  std::uint32_t uncertainty_counts = 0;
  /// uncertainty_counts as an angle; +inf when a count was lost (kCountLost).
  double uncertainty_rad = 0.0;
};

struct DriverCounters {
  std::uint64_t polls = 0;
  std::uint64_t events = 0;
  std::uint64_t source_overflows = 0;  ///< growth of the source's overflows()
  std::uint64_t read_errors = 0;
  std::uint64_t unknown_line_events = 0;  ///< events on a line no encoder uses
  std::uint64_t truncated_polls = 0;      ///< polls that stopped at max_events_per_poll
  std::uint64_t reinitializations = 0;
};

class EncoderDriver {
 public:
  static constexpr std::size_t kReadChunk = 64;

  EncoderDriver(hal::GpioEdgeSource& source, const EncoderDriverConfig& config);

  /// kInvalidArgument for a bad config (validate()); a read_line() error as returned.
  [[nodiscard]] hal::Status init(std::uint64_t now_ns);
  /// kNotConfigured before init() succeeded; a read error of the source (counted; the
  /// readings are not valid for this poll).
  [[nodiscard]] hal::Status poll(std::uint64_t now_ns);

  [[nodiscard]] const EncoderReading& reading(Joint joint) const {
    return readings_[static_cast<std::size_t>(joint)];
  }
  [[nodiscard]] const ChannelCounters& counters(Joint joint) const {
    return channels_[static_cast<std::size_t>(joint)].counters();
  }
  [[nodiscard]] const DriverCounters& counters() const { return counters_; }
  /// Every fault the driver and its channels counted (lost or unknown events, read errors,
  /// truncated polls, re-initializations; illegal transitions, rejected or mismatched index
  /// pulses, storms, count faults): what the health monitor watches grow.
  [[nodiscard]] std::uint64_t fault_total() const;
  [[nodiscard]] const QuadratureChannel& channel(Joint joint) const {
    return channels_[static_cast<std::size_t>(joint)];
  }
  void clear_fault(Joint joint) { channels_[static_cast<std::size_t>(joint)].clear_fault(); }
  [[nodiscard]] bool initialized() const { return state_ == State::kRun; }

 private:
  enum class State : std::uint8_t { kReset, kRun };
  static constexpr std::uint8_t kNoLine = 0xFF;

  [[nodiscard]] hal::Status start_channels();
  void dispatch(const hal::EdgeEvent& event);
  void update_readings(bool read_ok);

  hal::GpioEdgeSource& source_;
  EncoderDriverConfig config_;
  State state_ = State::kReset;
  std::array<QuadratureChannel, kEncoderCount> channels_{};
  std::array<EncoderReading, kEncoderCount> readings_{};
  std::array<std::uint32_t, kEncoderCount> edges_in_poll_{};
  std::array<std::uint8_t, 256> line_map_{};  ///< line -> (encoder << 2) | role, or kNoLine
  std::uint64_t last_poll_ns_ = 0;
  std::uint64_t first_event_ns_ = 0;
  bool have_first_event_ = false;
  std::uint64_t last_overflows_ = 0;
  std::uint32_t consecutive_errors_ = 0;
  bool behind_ = false;  ///< the last poll stopped at max_events_per_poll
  DriverCounters counters_{};
  std::array<hal::EdgeEvent, kReadChunk> chunk_{};
};

}  // namespace gimbal::drivers::encoder
