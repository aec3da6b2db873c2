// One incremental encoder: x4 decoding of timestamped A/B edges, the index reference, the
// count and angle with wrap-around, and the rate from edge timestamps. No I/O: the driver
// feeds it the edges of its lines (EncoderDriver), a test can feed it directly.
//
// Contract (docs/drivers/encoder.md):
// - start(ab_state) sets the line levels read at start-up; edges before start() are ignored.
// - on_edge() takes the edges in timestamp order. Each edge is held back until the next edge
//   (or flush()) shows whether it pairs with it:
//     * the same line back to its level within glitch_filter_ns: a glitch, both dropped;
//     * the other line within simultaneous_ns: both lines changed at once, illegal;
//   otherwise it is applied alone: a legal transition counts +-1, an edge that leaves the
//   state unchanged (its line was already at that level: an edge was missed) is illegal.
//   Illegal transitions are counted and never counted as motion.
// - The first index rising edge (in index_ab_state when gated) makes its cell count 0; later
//   ones check count % counts_per_rev == 0 (within index_tolerance_counts): a mismatch is
//   counted and, with reindex_on_mismatch, the count is re-latched to the index.
// - The count's uncertainty (uncertainty_counts()): how far position_counts() may be from the
//   truth since the last reference. Each illegal edge adds 2 counts (an edge pair missed
//   between two edges the decoder saw); a storm, lost events (mark_fault()) or a restart make
//   it kCountLost (unknown). An index that confirms or re-latches the count, or clear_fault(),
//   sets it to 0; an index that finds the count off and does not re-latch sets it to the error
//   it measured. referenced() is true while the count is known exactly: uncertainty 0 and,
//   with an index, the index seen.
// - finish_poll(now_ns) ends a poll: it applies held edges older than the pairing windows and
//   updates the rate: counts between the last edge of the previous poll and the last edge of
//   this one over their time difference; with no new edge the rate is bounded by one count
//   over the time since the last edge, and zero after standstill_timeout_ns.
#pragma once

#include <cstdint>

#include "gimbal/drivers/encoder/encoder_config.hpp"

namespace gimbal::drivers::encoder {

enum class LineRole : std::uint8_t { kA, kB, kIndex };

struct LineEdge {
  std::uint64_t time_ns = 0;
  LineRole role = LineRole::kA;
  bool level = false;  ///< the level after the edge (rising: true)
};

struct ChannelCounters {
  std::uint64_t edges = 0;               ///< edges taken (all lines)
  std::uint64_t counts_forward = 0;      ///< legal +1 transitions
  std::uint64_t counts_backward = 0;     ///< legal -1 transitions
  std::uint64_t illegal_no_change = 0;   ///< an edge that did not change the state
  std::uint64_t illegal_both_lines = 0;  ///< both lines changed at once
  std::uint64_t glitches = 0;            ///< edge pairs dropped by the glitch filter
  std::uint64_t index_pulses = 0;        ///< index rising edges accepted
  std::uint64_t index_rejected = 0;      ///< index edges outside index_ab_state
  std::uint64_t index_mismatches = 0;    ///< index found the count off by more than tolerance
  std::uint64_t storms = 0;              ///< polls with more edges than max speed allows
  std::uint64_t faults = 0;              ///< illegal, storm or lost-event faults in all
  bool operator==(const ChannelCounters&) const = default;
};

/// uncertainty_counts() when the count is unknown (storm, lost events, restart).
inline constexpr std::uint32_t kCountLost = 0xFFFF'FFFFU;
/// The uncertainty an illegal edge adds: a pair of edges missed between two that were seen.
inline constexpr std::uint32_t kIllegalEdgeCounts = 2;

class QuadratureChannel {
 public:
  QuadratureChannel() = default;
  explicit QuadratureChannel(const EncoderConfig& config) : config_(config) {}

  /// The levels read at start-up ((A << 1) | B); keeps the count and the index reference
  /// (a restart after lost events marks a fault instead).
  void start(std::uint8_t ab_state);
  void on_edge(const LineEdge& edge);
  void finish_poll(std::uint64_t now_ns);
  /// Events of this encoder may have been lost (source overflow, storm, re-initialization).
  void mark_fault();
  void mark_storm();
  /// Clears fault_since_index and the uncertainty (for an encoder without index, after the
  /// integrator re-zeroed: the caller vouches for the count).
  void clear_fault() {
    fault_since_index_ = false;
    uncertainty_counts_ = 0;
  }

  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] std::uint8_t ab_state() const { return state_; }
  /// Count since the reference (index or start-up), not wrapped.
  [[nodiscard]] std::int64_t position_counts() const { return position_; }
  /// Count within the revolution, [0, counts_per_rev).
  [[nodiscard]] std::uint32_t count() const;
  [[nodiscard]] double angle_rad() const;
  /// angle_rad() continuous over revolutions.
  [[nodiscard]] double continuous_angle_rad() const;
  [[nodiscard]] double rate_rad_s() const;
  [[nodiscard]] bool index_seen() const { return index_seen_; }
  [[nodiscard]] bool fault_since_index() const { return fault_since_index_; }
  /// Counts the count may be off by since the last reference; kCountLost when unknown.
  [[nodiscard]] std::uint32_t uncertainty_counts() const { return uncertainty_counts_; }
  /// The count is known exactly: no uncertainty and, with an index, the index seen.
  [[nodiscard]] bool referenced() const {
    return uncertainty_counts_ == 0 && (!config_.has_index || index_seen_);
  }
  [[nodiscard]] const ChannelCounters& counters() const { return counters_; }
  [[nodiscard]] const EncoderConfig& config() const { return config_; }

 private:
  void apply(const LineEdge& edge);
  void apply_pair(const LineEdge& first, const LineEdge& second);
  void apply_ab_state(std::uint8_t new_state, std::uint64_t time_ns);
  void count_step(std::int8_t step, std::uint64_t time_ns);
  void apply_index(const LineEdge& edge);
  void shift_position(std::int64_t delta);
  /// A fault that leaves the count off by up to `counts` more (kCountLost: unknown).
  void fault(std::uint32_t counts);
  void referenced_again();

  EncoderConfig config_{};
  bool started_ = false;
  std::uint8_t state_ = 0;
  std::int64_t position_ = 0;
  bool index_seen_ = false;
  bool fault_since_index_ = false;
  std::uint32_t uncertainty_counts_ = 0;
  bool has_held_ = false;
  LineEdge held_{};
  // Rate: the last counted edge, and the reference (last counted edge of an earlier poll).
  bool has_ref_ = false;
  std::uint32_t new_edges_ = 0;
  std::uint64_t last_time_ns_ = 0;
  std::int64_t last_position_ = 0;
  std::uint64_t ref_time_ns_ = 0;
  std::int64_t ref_position_ = 0;
  double rate_counts_s_ = 0.0;
  ChannelCounters counters_{};
};

}  // namespace gimbal::drivers::encoder
