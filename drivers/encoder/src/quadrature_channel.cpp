#include "gimbal/drivers/encoder/quadrature_channel.hpp"

#include <algorithm>
#include <cmath>

#include "gimbal/drivers/encoder/quadrature.hpp"

namespace gimbal::drivers::encoder {

void QuadratureChannel::start(std::uint8_t ab_state) {
  if (started_) {
    fault(kCountLost);  // a restart means edges may have been missed
  }
  state_ = ab_state & 3U;
  has_held_ = false;
  started_ = true;
}

void QuadratureChannel::on_edge(const LineEdge& edge) {
  if (!started_) {
    return;
  }
  ++counters_.edges;
  if (!has_held_) {
    held_ = edge;
    has_held_ = true;
    return;
  }
  const LineEdge first = held_;
  const std::uint64_t dt_ns = edge.time_ns >= first.time_ns ? edge.time_ns - first.time_ns : 0U;
  if (first.role == edge.role && first.level != edge.level && dt_ns < config_.glitch_filter_ns) {
    ++counters_.glitches;
    has_held_ = false;
    return;
  }
  if (first.role != LineRole::kIndex && edge.role != LineRole::kIndex && first.role != edge.role &&
      dt_ns <= config_.simultaneous_ns) {
    apply_pair(first, edge);
    has_held_ = false;
    return;
  }
  apply(first);
  held_ = edge;
}

void QuadratureChannel::finish_poll(std::uint64_t now_ns) {
  if (has_held_) {
    const std::uint64_t window_ns = std::max(config_.glitch_filter_ns, config_.simultaneous_ns);
    if (now_ns >= held_.time_ns && now_ns - held_.time_ns > window_ns) {
      apply(held_);
      has_held_ = false;
    }
  }
  if (new_edges_ > 0) {
    if (last_time_ns_ > ref_time_ns_) {
      rate_counts_s_ = static_cast<double>(last_position_ - ref_position_) * 1e9 /
                       static_cast<double>(last_time_ns_ - ref_time_ns_);
    } else {
      rate_counts_s_ = 0.0;  // only the first edge ever: no interval yet
    }
    ref_time_ns_ = last_time_ns_;
    ref_position_ = last_position_;
    new_edges_ = 0;
  } else if (has_ref_) {
    const std::uint64_t since_ns = now_ns > ref_time_ns_ ? now_ns - ref_time_ns_ : 0U;
    if (since_ns >= config_.standstill_timeout_ns) {
      rate_counts_s_ = 0.0;
    } else if (since_ns > 0) {
      // No edge for since_ns: the encoder moved less than one count in that time.
      const double bound = 1e9 / static_cast<double>(since_ns);
      rate_counts_s_ = std::clamp(rate_counts_s_, -bound, bound);
    }
  }
}

void QuadratureChannel::mark_fault() { fault(kCountLost); }

void QuadratureChannel::mark_storm() {
  ++counters_.storms;
  fault(kCountLost);
}

std::uint32_t QuadratureChannel::count() const {
  return static_cast<std::uint32_t>(wrap_count(position_, config_.counts_per_rev()));
}

double QuadratureChannel::angle_rad() const {
  return counts_to_angle_rad(position_, config_.counts_per_rev(), config_.direction,
                             config_.offset_rad);
}

double QuadratureChannel::continuous_angle_rad() const {
  return counts_to_continuous_angle_rad(position_, config_.counts_per_rev(), config_.direction,
                                        config_.offset_rad);
}

double QuadratureChannel::rate_rad_s() const {
  return counts_to_rate_rad_s(rate_counts_s_, config_.counts_per_rev(), config_.direction);
}

void QuadratureChannel::apply(const LineEdge& edge) {
  switch (edge.role) {
    case LineRole::kA:
      apply_ab_state(with_line(state_, kBitA, edge.level), edge.time_ns);
      break;
    case LineRole::kB:
      apply_ab_state(with_line(state_, kBitB, edge.level), edge.time_ns);
      break;
    case LineRole::kIndex:
      apply_index(edge);
      break;
  }
}

void QuadratureChannel::apply_pair(const LineEdge& first, const LineEdge& second) {
  std::uint8_t next = state_;
  for (const LineEdge* e : {&first, &second}) {
    next = with_line(next, e->role == LineRole::kA ? kBitA : kBitB, e->level);
  }
  const auto changed = static_cast<std::uint8_t>(state_ ^ next);
  if (changed == 3U) {
    ++counters_.illegal_both_lines;
    fault(kIllegalEdgeCounts);
    state_ = next;  // resynchronize to the lines; the two counts are lost, not guessed
    return;
  }
  // One or both edges left their line unchanged: each such edge is illegal on its own.
  const std::uint32_t illegal = changed == 0U ? 2U : 1U;
  counters_.illegal_no_change += illegal;
  fault(illegal * kIllegalEdgeCounts);
  if (changed != 0U) {
    count_step(transition(state_, next), second.time_ns);
    state_ = next;
  }
}

void QuadratureChannel::apply_ab_state(std::uint8_t new_state, std::uint64_t time_ns) {
  const std::int8_t step = transition(state_, new_state);
  if (new_state == state_) {
    ++counters_.illegal_no_change;
    fault(kIllegalEdgeCounts);
    return;
  }
  count_step(step, time_ns);  // one line changed: always +-1
  state_ = new_state;
}

void QuadratureChannel::count_step(std::int8_t step, std::uint64_t time_ns) {
  position_ += step;
  ++(step > 0 ? counters_.counts_forward : counters_.counts_backward);
  if (!has_ref_) {
    // The first edge ever: the rate's reference, so the first poll's edges already give a rate.
    has_ref_ = true;
    ref_time_ns_ = time_ns;
    ref_position_ = position_;
  }
  last_time_ns_ = time_ns;
  last_position_ = position_;
  ++new_edges_;
}

void QuadratureChannel::apply_index(const LineEdge& edge) {
  if (!config_.has_index || !edge.level) {
    return;  // the reference is the rising edge
  }
  if (config_.index_ab_state >= 0 && state_ != static_cast<std::uint8_t>(config_.index_ab_state)) {
    ++counters_.index_rejected;
    return;
  }
  ++counters_.index_pulses;
  const auto cpr = static_cast<std::int64_t>(config_.counts_per_rev());
  const std::int64_t error = wrap_count_error(position_, cpr);
  if (!index_seen_) {
    index_seen_ = true;
    shift_position(-position_);
    referenced_again();
    return;
  }
  if (std::llabs(error) > static_cast<std::int64_t>(config_.index_tolerance_counts)) {
    ++counters_.index_mismatches;
    if (config_.reindex_on_mismatch) {
      shift_position(-error);
      referenced_again();
    } else {
      // The index measured the count's error, and the count is kept: it is off by that much.
      fault_since_index_ = true;
      uncertainty_counts_ = static_cast<std::uint32_t>(std::llabs(error));
    }
    return;
  }
  referenced_again();  // the count is confirmed by the index
}

void QuadratureChannel::shift_position(std::int64_t delta) {
  position_ += delta;
  last_position_ += delta;
  ref_position_ += delta;
}

void QuadratureChannel::fault(std::uint32_t counts) {
  ++counters_.faults;
  fault_since_index_ = true;
  uncertainty_counts_ =
      counts >= kCountLost - uncertainty_counts_ ? kCountLost : uncertainty_counts_ + counts;
}

void QuadratureChannel::referenced_again() {
  fault_since_index_ = false;
  uncertainty_counts_ = 0;
}

}  // namespace gimbal::drivers::encoder
