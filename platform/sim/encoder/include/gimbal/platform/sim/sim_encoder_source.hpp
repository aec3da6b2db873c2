// Simulated incremental encoders at edge-event level: a hal::GpioEdgeSource whose A, B and
// index edges come from the joint trajectory, with their interpolated times, as a real disk
// would produce them (ArduPilot SITL / Zephyr emul style: the real decoder runs on it).
//
// The disk of channel k: phase v = direction * (angle - index_angle_rad) * 4 lines / (2 pi),
// in counts. Cell n = floor(v) has quadrature state (n mod 4) -> AB = 10, 11, 01, 00, so an
// increasing angle (direction +1) runs 00 -> 10 -> 11 -> 01 (A leads B). The index is high
// for v mod (4 lines) in [0.25, 0.75): inside cell 0, gated to AB = 10 (index_ab_state 2), so
// a decoder configured with offset_rad = index_angle_rad reads the cell centre
// index_angle_rad + direction * half a count there.
//
// Physics face: reset(t_ns, angles) sets the start without edges; advance(t_ns, angles) moves
// every channel linearly from the previous angle to the new one over (t_prev, t_ns] and queues
// the edges crossed, merged in time order. Angles may be wrapped: each step is taken the short
// way round (less than half a revolution per step).
//
// Faults (each applies to the next advance() call, then is spent):
// - inject_glitch(ch, line, width_ns, delay_ns): a spurious pulse (two edges) delay_ns after
//   the step's start (default: mid-step).
// - inject_simultaneous(ch, n): n times, in a step with an A and a B edge of ch, the second
//   comes early, with the first's timestamp: both lines change at once, an illegal transition
//   the decoder sees when the count goes wrong (armed across steps until spent).
// - inject_illegal(ch, n, width_ns): each of the next n A/B edges of ch comes with a pulse of
//   width_ns on the other line that starts with it (crosstalk): both lines change at once, an
//   illegal transition, whenever the joint moves at all; then the other line returns.
// - drop_edges(ch, n): the next n A/B edges of ch change the line but queue no event.
// - inject_storm(ch, line, pulses, period_ns): pulses spurious pulses from the step start.
// - suppress_index(ch, n): the next n index pulses of ch (rising and falling edge) change the
//   line but queue no event (a missing index; a spurious one is inject_glitch on kIndex). On a
//   channel without index it does nothing.
// Stats count what was injected; storm_steps / consecutive_storm_steps() the steps that carried
// a storm (the truth a fault soak checks a driver's storm detection against).
// Queue overflow: at queue_capacity pending events, new events are dropped (newest lost, as
// the kernel's kfifo does) and overflows() counts them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "gimbal/hal/gpio_edges.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::sim {

struct SimEncoderChannel {
  std::uint8_t line_a = 0;
  std::uint8_t line_b = 1;
  std::uint8_t line_index = 2;
  bool has_index = true;
  std::uint32_t lines_per_rev = 10000;
  std::int8_t direction = 1;     ///< mounting: -1 reverses the disk
  double index_angle_rad = 0.0;  ///< joint angle where the index cell starts
};

struct SimEncoderConfig {
  std::vector<SimEncoderChannel> channels = {
      SimEncoderChannel{.line_a = 0, .line_b = 1, .line_index = 2},
      SimEncoderChannel{.line_a = 3, .line_b = 4, .line_index = 5},
      SimEncoderChannel{.line_a = 6, .line_b = 7, .line_index = 8}};
  std::uint8_t line_count = 9;
  std::size_t queue_capacity = 16384;
};

enum class SimLine : std::uint8_t { kA, kB, kIndex };

struct SimEncoderStats {
  std::uint64_t edges_queued = 0;
  std::uint64_t edges_dropped = 0;     ///< by drop_edges()
  std::uint64_t glitch_edges = 0;      ///< spurious edges (glitches and storms)
  std::uint64_t simultaneous = 0;      ///< edge pairs given one timestamp
  std::uint64_t illegal = 0;           ///< edges given a crosstalk pulse (inject_illegal)
  std::uint64_t storm_steps = 0;       ///< advance() steps that carried a storm
  std::uint64_t index_suppressed = 0;  ///< index edges suppressed
};

class SimEncoderSource final : public hal::GpioEdgeSource {
 public:
  explicit SimEncoderSource(SimEncoderConfig config);

  void reset(std::uint64_t t_ns, std::span<const double> angles_rad);
  void advance(std::uint64_t t_ns, std::span<const double> angles_rad);
  /// One-channel convenience.
  void advance(std::uint64_t t_ns, double angle_rad) { advance(t_ns, std::span(&angle_rad, 1)); }

  static constexpr std::uint64_t kMidStep = ~std::uint64_t{0};
  void inject_glitch(std::size_t ch, SimLine line, std::uint64_t width_ns,
                     std::uint64_t delay_ns = kMidStep);
  void inject_simultaneous(std::size_t ch, std::uint32_t n = 1);
  void inject_illegal(std::size_t ch, std::uint32_t n, std::uint64_t width_ns = 2000);
  void drop_edges(std::size_t ch, std::uint32_t n);
  void inject_storm(std::size_t ch, SimLine line, std::uint32_t pulses, std::uint64_t period_ns);
  void suppress_index(std::size_t ch, std::uint32_t n);

  [[nodiscard]] std::size_t pending() const { return queue_.size(); }
  [[nodiscard]] const SimEncoderStats& stats() const { return stats_; }
  /// Injected events spent on channel ch's lines (glitch and storm pulses, crosstalk pulses,
  /// merged pairs, dropped edges, suppressed index edges): what may have cost it counts.
  [[nodiscard]] std::uint64_t disturbances(std::size_t ch) const { return disturbed_.at(ch); }
  /// Steps in a row, up to the last advance(), that carried a storm (on any channel).
  [[nodiscard]] std::uint32_t consecutive_storm_steps() const { return storm_run_; }
  /// Injections armed and not yet spent (pulses, simultaneous pairs, edges to drop or suppress).
  [[nodiscard]] std::uint64_t pending_faults() const;
  /// The disk phase of a channel in counts (v above), for tests.
  [[nodiscard]] double phase_counts(std::size_t ch) const;

 private:
  struct Pulse {
    std::size_t ch;
    SimLine line;
    std::uint32_t count;
    std::uint64_t width_ns;
    std::uint64_t period_ns;
    std::uint64_t delay_ns;
    bool storm;
  };
  struct StepEdge {
    std::uint64_t time_ns;
    std::uint8_t line;
    bool level;   ///< level after the edge (for toggles: filled in when walked)
    bool toggle;  ///< injected: flips the line
    bool dropped;
    std::size_t ch;
    bool ab;               ///< an A or B edge of the disk
    bool hold = false;     ///< held back for a simultaneous pair
    bool release = false;  ///< the held edge of its channel goes out just before this one
  };

  gimbal::Result<std::size_t, hal::Error> DoReadEvents(std::span<hal::EdgeEvent> out) override;
  gimbal::Result<bool, hal::Error> DoReadLine(std::uint8_t line) override;
  [[nodiscard]] std::uint8_t DoLineCount() const override { return config_.line_count; }
  [[nodiscard]] std::uint64_t DoOverflows() const override { return overflows_; }

  void disk_edges(std::size_t ch, double v0, double v1, std::uint64_t t0, std::uint64_t t1);
  [[nodiscard]] std::uint8_t line_of(std::size_t ch, SimLine line) const;
  void push(const hal::EdgeEvent& e);
  void set_true_levels();

  SimEncoderConfig config_;
  std::vector<double> angle_rad_;  ///< last input angle per channel (as given)
  std::vector<double> phase_;      ///< unwrapped disk phase per channel, counts
  std::vector<bool> level_;        ///< per line
  std::uint64_t time_ns_ = 0;
  std::deque<hal::EdgeEvent> queue_;
  std::uint64_t overflows_ = 0;
  std::vector<StepEdge> step_;
  std::vector<Pulse> pulses_;
  std::vector<std::uint32_t> simultaneous_;  ///< per channel, pairs still to merge
  std::vector<std::uint32_t> illegal_;       ///< per channel, edges still to give crosstalk
  std::vector<std::uint64_t> illegal_width_ns_;
  std::vector<std::uint32_t> drop_;        ///< per channel, edges still to drop
  std::vector<std::uint64_t> index_drop_;  ///< per channel, index edges still to suppress
  std::uint32_t storm_run_ = 0;
  std::vector<std::uint64_t> disturbed_;  ///< per channel
  SimEncoderStats stats_{};
};

}  // namespace gimbal::sim
