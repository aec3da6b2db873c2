#include "gimbal/drivers/encoder/encoder_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include "gimbal/drivers/encoder/quadrature.hpp"

namespace gimbal::drivers::encoder {

hal::Status validate(const EncoderConfig& c) {
  const bool lines_ok = c.lines_per_rev > 0 && c.lines_per_rev <= (1U << 29);
  const bool dir_ok = c.direction == 1 || c.direction == -1;
  const bool speed_ok = std::isfinite(c.max_speed_rad_s) && c.max_speed_rad_s > 0.0;
  const bool offset_ok = std::isfinite(c.offset_rad);
  const bool gate_ok = c.index_ab_state >= -1 && c.index_ab_state <= 3;
  if (!(lines_ok && dir_ok && speed_ok && offset_ok && gate_ok)) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  // The pairing windows must stay well below the shortest legal edge spacing.
  const double half_period_ns = 0.5e9 / c.max_edges_per_s();
  if (static_cast<double>(c.glitch_filter_ns) >= half_period_ns ||
      static_cast<double>(c.simultaneous_ns) >= half_period_ns) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  return {};
}

hal::Status validate(const EncoderDriverConfig& config, std::uint8_t line_count) {
  std::array<bool, 256> used{};
  for (const EncoderConfig& c : config.encoders) {
    if (!validate(c)) {
      return std::unexpected(hal::Error::kInvalidArgument);
    }
    std::array<std::uint8_t, 3> lines = {c.line_a, c.line_b, c.line_index};
    const std::size_t n = c.has_index ? 3U : 2U;
    for (std::size_t i = 0; i < n; ++i) {
      if (lines[i] >= line_count || used[lines[i]]) {
        return std::unexpected(hal::Error::kInvalidArgument);
      }
      used[lines[i]] = true;
    }
  }
  if (config.max_events_per_poll == 0) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  return {};
}

EncoderDriver::EncoderDriver(hal::GpioEdgeSource& source, const EncoderDriverConfig& config)
    : source_(source), config_(config) {
  line_map_.fill(kNoLine);
  for (std::size_t i = 0; i < kEncoderCount; ++i) {
    channels_[i] = QuadratureChannel(config_.encoders[i]);
  }
}

hal::Status EncoderDriver::init(std::uint64_t now_ns) {
  state_ = State::kReset;
  if (!validate(config_, source_.line_count())) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  line_map_.fill(kNoLine);
  for (std::size_t i = 0; i < kEncoderCount; ++i) {
    const EncoderConfig& c = config_.encoders[i];
    const auto enc = static_cast<std::uint8_t>(i << 2U);
    line_map_[c.line_a] = static_cast<std::uint8_t>(enc | static_cast<std::uint8_t>(LineRole::kA));
    line_map_[c.line_b] = static_cast<std::uint8_t>(enc | static_cast<std::uint8_t>(LineRole::kB));
    if (c.has_index) {
      line_map_[c.line_index] =
          static_cast<std::uint8_t>(enc | static_cast<std::uint8_t>(LineRole::kIndex));
    }
  }
  // Stale events predate the levels about to be read: drop them (bounded).
  for (std::uint32_t drained = 0; drained < config_.max_events_per_poll;) {
    auto n = source_.read_events(chunk_);
    if (!n) {
      return std::unexpected(n.error());
    }
    if (*n == 0) {
      break;
    }
    drained += static_cast<std::uint32_t>(*n);
  }
  if (hal::Status s = start_channels(); !s) {
    return s;
  }
  last_overflows_ = source_.overflows();
  last_poll_ns_ = now_ns;
  consecutive_errors_ = 0;
  behind_ = false;
  state_ = State::kRun;
  update_readings(true);
  return {};
}

hal::Status EncoderDriver::start_channels() {
  for (std::size_t i = 0; i < kEncoderCount; ++i) {
    const EncoderConfig& c = config_.encoders[i];
    auto a = source_.read_line(c.line_a);
    auto b = source_.read_line(c.line_b);
    if (!a || !b) {
      return std::unexpected(!a ? a.error() : b.error());
    }
    channels_[i].start(static_cast<std::uint8_t>((*a ? kBitA : 0U) | (*b ? kBitB : 0U)));
  }
  return {};
}

hal::Status EncoderDriver::poll(std::uint64_t now_ns) {
  if (state_ != State::kRun) {
    if (consecutive_errors_ < config_.max_consecutive_read_errors) {
      return std::unexpected(hal::Error::kNotConfigured);
    }
    ++counters_.reinitializations;
    if (hal::Status s = init(now_ns); !s) {
      return s;
    }
  }
  ++counters_.polls;
  edges_in_poll_.fill(0);
  have_first_event_ = false;
  hal::Status result{};
  std::uint32_t taken = 0;
  while (taken < config_.max_events_per_poll) {
    const std::size_t want = std::min<std::size_t>(kReadChunk, config_.max_events_per_poll - taken);
    auto n = source_.read_events(std::span<hal::EdgeEvent>(chunk_.data(), want));
    if (!n) {
      ++counters_.read_errors;
      result = std::unexpected(n.error());
      break;
    }
    for (std::size_t k = 0; k < *n; ++k) {
      dispatch(chunk_[k]);
    }
    taken += static_cast<std::uint32_t>(*n);
    if (*n < want) {
      break;
    }
  }
  // A poll that stopped at its bound may have left edges queued: the counts are behind the
  // shafts (by up to the queue) until a poll drains it, and not valid until then.
  behind_ = result && taken >= config_.max_events_per_poll;
  if (behind_) {
    ++counters_.truncated_polls;
  }
  counters_.events += taken;

  const std::uint64_t overflows = source_.overflows();
  if (overflows != last_overflows_) {
    counters_.source_overflows += overflows - last_overflows_;
    last_overflows_ = overflows;
    for (QuadratureChannel& ch : channels_) {
      ch.mark_fault();  // which encoder lost events is unknown: all are suspect
    }
  }

  // Storms: more edges than max speed allows over the window the events cover.
  const std::uint64_t window_start_ns =
      have_first_event_ ? std::min(last_poll_ns_, first_event_ns_) : last_poll_ns_;
  const double window_s =
      now_ns > window_start_ns ? static_cast<double>(now_ns - window_start_ns) * 1e-9 : 0.0;
  for (std::size_t i = 0; i < kEncoderCount; ++i) {
    const EncoderConfig& c = config_.encoders[i];
    const double allowed = std::ceil(c.max_edges_per_s() * window_s) + c.storm_margin_edges;
    readings_[i].storm = static_cast<double>(edges_in_poll_[i]) > allowed;
    if (readings_[i].storm) {
      channels_[i].mark_storm();
    }
    channels_[i].finish_poll(now_ns);
  }
  last_poll_ns_ = now_ns;

  if (result) {
    consecutive_errors_ = 0;
  } else if (++consecutive_errors_ >= config_.max_consecutive_read_errors) {
    state_ = State::kReset;  // the next poll re-initializes
  }
  update_readings(result.has_value());
  return result;
}

void EncoderDriver::dispatch(const hal::EdgeEvent& event) {
  const std::uint8_t code = line_map_[event.line];
  if (code == kNoLine) {
    ++counters_.unknown_line_events;
    return;
  }
  if (!have_first_event_) {
    have_first_event_ = true;
    first_event_ns_ = event.time_ns;
  }
  const std::size_t enc = code >> 2U;
  ++edges_in_poll_[enc];
  channels_[enc].on_edge(LineEdge{.time_ns = event.time_ns,
                                  .role = static_cast<LineRole>(code & 3U),
                                  .level = event.edge == hal::Edge::kRising});
}

std::uint64_t EncoderDriver::fault_total() const {
  const DriverCounters& d = counters_;
  std::uint64_t n = d.source_overflows + d.read_errors + d.unknown_line_events + d.truncated_polls +
                    d.reinitializations;
  for (const QuadratureChannel& ch : channels_) {
    const ChannelCounters& c = ch.counters();
    n += c.illegal_no_change + c.illegal_both_lines + c.index_rejected + c.index_mismatches +
         c.storms + c.faults;
  }
  return n;
}

void EncoderDriver::update_readings(bool read_ok) {
  for (std::size_t i = 0; i < kEncoderCount; ++i) {
    const QuadratureChannel& ch = channels_[i];
    EncoderReading& r = readings_[i];
    r.angle_rad = ch.angle_rad();
    r.continuous_angle_rad = ch.continuous_angle_rad();
    r.rate_rad_s = ch.rate_rad_s();
    r.count = ch.count();
    r.index_seen = ch.index_seen();
    r.fault_since_index = ch.fault_since_index();
    r.referenced = ch.referenced();
    r.uncertainty_counts = ch.uncertainty_counts();
    r.uncertainty_rad = r.uncertainty_counts == kCountLost
                            ? std::numeric_limits<double>::infinity()
                            : static_cast<double>(r.uncertainty_counts) * 2.0 * std::numbers::pi /
                                  static_cast<double>(ch.config().counts_per_rev());
    r.behind = behind_;
    r.valid = state_ == State::kRun && read_ok && !r.storm && !behind_ &&
              (!ch.config().has_index || ch.index_seen());
  }
}

}  // namespace gimbal::drivers::encoder
