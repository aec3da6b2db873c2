#include "gimbal/platform/sim/sim_encoder_source.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <utility>

#include "gimbal/estimator/units.hpp"

namespace gimbal::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

using est::wrap_pi;

std::int64_t cell_mod4(std::int64_t n) { return ((n % 4) + 4) % 4; }
bool a_of_cell(std::int64_t n) { return cell_mod4(n) <= 1; }
bool b_of_cell(std::int64_t n) {
  const std::int64_t q = cell_mod4(n);
  return q == 1 || q == 2;
}

}  // namespace

SimEncoderSource::SimEncoderSource(SimEncoderConfig config)
    : config_(std::move(config)),
      angle_rad_(config_.channels.size(), 0.0),
      phase_(config_.channels.size(), 0.0),
      level_(config_.line_count, false),
      simultaneous_(config_.channels.size(), 0U),
      illegal_(config_.channels.size(), 0U),
      illegal_width_ns_(config_.channels.size(), 2000U),
      drop_(config_.channels.size(), 0U),
      index_drop_(config_.channels.size(), 0U),
      disturbed_(config_.channels.size(), 0U) {
  reset(0, std::vector<double>(config_.channels.size(), 0.0));
}

double SimEncoderSource::phase_counts(std::size_t ch) const { return phase_.at(ch); }

std::uint8_t SimEncoderSource::line_of(std::size_t ch, SimLine line) const {
  const SimEncoderChannel& c = config_.channels[ch];
  switch (line) {
    case SimLine::kA:
      return c.line_a;
    case SimLine::kB:
      return c.line_b;
    case SimLine::kIndex:
      return c.line_index;
  }
  return c.line_a;
}

void SimEncoderSource::reset(std::uint64_t t_ns, std::span<const double> angles_rad) {
  assert(angles_rad.size() == config_.channels.size());
  time_ns_ = t_ns;
  queue_.clear();
  for (std::size_t ch = 0; ch < config_.channels.size(); ++ch) {
    const SimEncoderChannel& c = config_.channels[ch];
    angle_rad_[ch] = angles_rad[ch];
    phase_[ch] = static_cast<double>(c.direction) * (angles_rad[ch] - c.index_angle_rad) * 4.0 *
                 static_cast<double>(c.lines_per_rev) / kTwoPi;
  }
  set_true_levels();
}

void SimEncoderSource::inject_glitch(std::size_t ch, SimLine line, std::uint64_t width_ns,
                                     std::uint64_t delay_ns) {
  pulses_.push_back(Pulse{ch, line, 1U, width_ns, 0U, delay_ns, false});
}
void SimEncoderSource::inject_simultaneous(std::size_t ch, std::uint32_t n) {
  simultaneous_.at(ch) += n;
}
void SimEncoderSource::inject_illegal(std::size_t ch, std::uint32_t n, std::uint64_t width_ns) {
  illegal_.at(ch) += n;
  illegal_width_ns_[ch] = width_ns;
}
void SimEncoderSource::drop_edges(std::size_t ch, std::uint32_t n) { drop_.at(ch) += n; }
void SimEncoderSource::inject_storm(std::size_t ch, SimLine line, std::uint32_t pulses,
                                    std::uint64_t period_ns) {
  pulses_.push_back(Pulse{ch, line, pulses, period_ns / 2U, period_ns, 1U, true});
}
void SimEncoderSource::suppress_index(std::size_t ch, std::uint32_t n) {
  if (config_.channels.at(ch).has_index) {  // a disk without index has none to lose
    index_drop_[ch] += 2U * static_cast<std::uint64_t>(n);
  }
}

std::uint64_t SimEncoderSource::pending_faults() const {
  std::uint64_t n = pulses_.size();
  for (std::size_t ch = 0; ch < config_.channels.size(); ++ch) {
    n += simultaneous_[ch] + illegal_[ch] + drop_[ch] + index_drop_[ch];
  }
  return n;
}

void SimEncoderSource::disk_edges(std::size_t ch, double v0, double v1, std::uint64_t t0,
                                  std::uint64_t t1) {
  if (v1 == v0) {
    return;
  }
  const SimEncoderChannel& c = config_.channels[ch];
  const bool up = v1 > v0;
  const double lo = std::min(v0, v1);
  const double hi = std::max(v0, v1);
  const auto dt = static_cast<double>(t1 - t0);
  auto time_at = [&](double b) {
    const double t = static_cast<double>(t0) + (b - v0) / (v1 - v0) * dt;
    return std::clamp(static_cast<std::uint64_t>(std::llround(t)), t0, t1);
  };
  // A/B: boundaries k in (lo, hi]; entering cell k going up, k - 1 going down.
  const auto k_first = static_cast<std::int64_t>(std::floor(lo)) + 1;
  const auto k_last = static_cast<std::int64_t>(std::floor(hi));
  for (std::int64_t k = k_first; k <= k_last; ++k) {
    const std::int64_t cell = up ? k : k - 1;
    const bool is_a = (k % 2) == 0;
    step_.push_back(StepEdge{time_at(static_cast<double>(k)), is_a ? c.line_a : c.line_b,
                             is_a ? a_of_cell(cell) : b_of_cell(cell), false, false, ch, true});
  }
  if (!c.has_index) {
    return;
  }
  const double period = 4.0 * static_cast<double>(c.lines_per_rev);
  for (const double o : {0.25, 0.75}) {
    const auto m_first = static_cast<std::int64_t>(std::floor((lo - o) / period)) + 1;
    const auto m_last = static_cast<std::int64_t>(std::floor((hi - o) / period));
    for (std::int64_t m = m_first; m <= m_last; ++m) {
      const double b = period * static_cast<double>(m) + o;
      const bool rises = (o == 0.25) == up;
      step_.push_back(StepEdge{time_at(b), c.line_index, rises, false, false, ch, false});
    }
  }
}

void SimEncoderSource::advance(std::uint64_t t_ns, std::span<const double> angles_rad) {
  assert(angles_rad.size() == config_.channels.size());
  assert(t_ns >= time_ns_);
  const std::uint64_t t0 = time_ns_;
  step_.clear();
  for (std::size_t ch = 0; ch < config_.channels.size(); ++ch) {
    const SimEncoderChannel& c = config_.channels[ch];
    const double d_rad = wrap_pi(angles_rad[ch] - angle_rad_[ch]);
    const double v0 = phase_[ch];
    const double v1 = v0 + static_cast<double>(c.direction) * d_rad * 4.0 *
                               static_cast<double>(c.lines_per_rev) / kTwoPi;
    disk_edges(ch, v0, v1, t0, t_ns);
    angle_rad_[ch] = angles_rad[ch];
    phase_[ch] = v1;
  }
  auto by_time = [](const StepEdge& x, const StepEdge& y) { return x.time_ns < y.time_ns; };
  std::stable_sort(step_.begin(), step_.end(), by_time);

  // Simultaneous A/B pairs and dropped edges act on the disk's own edges.
  std::vector<std::ptrdiff_t> first_ab(config_.channels.size(), -1);
  for (std::size_t i = 0; i < step_.size(); ++i) {
    StepEdge& e = step_[i];
    if (!e.ab) {
      if (index_drop_[e.ch] > 0) {  // the disk's index edges (no pulses are in step_ yet)
        --index_drop_[e.ch];
        e.dropped = true;
        ++stats_.index_suppressed;
        ++disturbed_[e.ch];
      }
      continue;
    }
    if (drop_[e.ch] > 0) {
      --drop_[e.ch];
      e.dropped = true;
      ++stats_.edges_dropped;
      ++disturbed_[e.ch];
      continue;
    }
    if (simultaneous_[e.ch] > 0) {
      const std::ptrdiff_t f = first_ab[e.ch];
      if (f >= 0 && step_[static_cast<std::size_t>(f)].line != e.line) {
        e.time_ns = step_[static_cast<std::size_t>(f)].time_ns;  // the second edge comes early
        --simultaneous_[e.ch];
        first_ab[e.ch] = -1;  // the next pair starts after this one
        ++stats_.simultaneous;
        ++disturbed_[e.ch];
      } else {
        first_ab[e.ch] = static_cast<std::ptrdiff_t>(i);
      }
    }
  }
  // Crosstalk: a pulse on the other line from the edge's time (after the disk's edges in the
  // stable sort below, so the decoder sees the edge, then the other line, at one time).
  for (std::size_t i = 0, n = step_.size(); i < n; ++i) {
    const StepEdge e = step_[i];
    if (e.ab && !e.dropped && illegal_[e.ch] > 0) {
      --illegal_[e.ch];
      ++stats_.illegal;
      ++disturbed_[e.ch];
      const SimEncoderChannel& c = config_.channels[e.ch];
      const std::uint8_t other = e.line == c.line_a ? c.line_b : c.line_a;
      const std::uint64_t off = std::min(e.time_ns + illegal_width_ns_[e.ch], t_ns);
      step_.push_back(StepEdge{e.time_ns, other, false, true, false, e.ch, false});
      step_.push_back(StepEdge{off, other, false, true, false, e.ch, false});
    }
  }
  // Spurious pulses: two toggles each.
  const std::uint64_t dt = t_ns - t0;
  bool storm = false;
  for (const Pulse& p : pulses_) {
    if (p.ch >= config_.channels.size()) {
      continue;
    }
    storm = storm || p.storm;
    disturbed_[p.ch] += p.count;
    const std::uint8_t line = line_of(p.ch, p.line);
    const std::uint64_t start = t0 + std::min(p.delay_ns == kMidStep ? dt / 2U : p.delay_ns, dt);
    for (std::uint32_t k = 0; k < p.count; ++k) {
      const std::uint64_t on = std::min(start + k * p.period_ns, t_ns);
      const std::uint64_t off = std::min(on + p.width_ns, t_ns);
      step_.push_back(StepEdge{on, line, false, true, false, p.ch, false});
      step_.push_back(StepEdge{off, line, false, true, false, p.ch, false});
      stats_.glitch_edges += 2U;
    }
  }
  pulses_.clear();
  stats_.storm_steps += storm ? 1U : 0U;
  storm_run_ = storm ? storm_run_ + 1U : 0U;
  std::stable_sort(step_.begin(), step_.end(), by_time);

  for (const StepEdge& e : step_) {
    const bool level = e.toggle ? !level_[e.line] : e.level;
    level_[e.line] = level;
    if (!e.dropped) {
      push(hal::EdgeEvent{e.time_ns, e.line, level ? hal::Edge::kRising : hal::Edge::kFalling});
    }
  }
  time_ns_ = t_ns;
  set_true_levels();  // read_line() gives the disk's levels whatever was injected
}

void SimEncoderSource::set_true_levels() {
  for (std::size_t ch = 0; ch < config_.channels.size(); ++ch) {
    const SimEncoderChannel& c = config_.channels[ch];
    const auto n = static_cast<std::int64_t>(std::floor(phase_[ch]));
    level_[c.line_a] = a_of_cell(n);
    level_[c.line_b] = b_of_cell(n);
    if (c.has_index) {
      const double period = 4.0 * static_cast<double>(c.lines_per_rev);
      const double r = phase_[ch] - period * std::floor(phase_[ch] / period);
      level_[c.line_index] = r >= 0.25 && r < 0.75;
    }
  }
}

void SimEncoderSource::push(const hal::EdgeEvent& e) {
  if (queue_.size() >= config_.queue_capacity) {
    ++overflows_;
    return;
  }
  queue_.push_back(e);
  ++stats_.edges_queued;
}

gimbal::Result<std::size_t, hal::Error> SimEncoderSource::DoReadEvents(
    std::span<hal::EdgeEvent> out) {
  std::size_t n = 0;
  while (n < out.size() && !queue_.empty()) {
    out[n++] = queue_.front();
    queue_.pop_front();
  }
  return n;
}

gimbal::Result<bool, hal::Error> SimEncoderSource::DoReadLine(std::uint8_t line) {
  return static_cast<bool>(level_[line]);
}

}  // namespace gimbal::sim
