#include "gimbal/lockstep/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <utility>

namespace gimbal::sim::lockstep {

namespace {

using sim::FaultEvent;
using sim::FaultKind;
namespace psim = sim;

std::uint64_t ns_of(double s) {
  return s <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(s * 1e9));
}

std::size_t channel_of(sim::FaultJoint j) { return static_cast<std::size_t>(j); }

psim::SimLine line_of(sim::FaultLine l) {
  switch (l) {
    case sim::FaultLine::kB:
      return psim::SimLine::kB;
    case sim::FaultLine::kIndex:
      return psim::SimLine::kIndex;
    case sim::FaultLine::kA:
      break;
  }
  return psim::SimLine::kA;
}

psim::SimDtgInjection dtg_injection(FaultKind k) {
  switch (k) {
    case FaultKind::kDtgGlitch:
      return psim::SimDtgInjection::kGlitch;
    case FaultKind::kDtgAllZero:
      return psim::SimDtgInjection::kAllZero;
    case FaultKind::kDtgAllOne:
      return psim::SimDtgInjection::kAllOne;
    case FaultKind::kDtgRepeat:
      return psim::SimDtgInjection::kRepeat;
    case FaultKind::kDtgDrop:
      return psim::SimDtgInjection::kDropSample;
    default:
      return psim::SimDtgInjection::kCorruptCrc;
  }
}

sim::can::FaultKind wire_kind(FaultKind k) {
  switch (k) {
    case FaultKind::kCanDelay:
      return sim::can::FaultKind::kDelay;
    case FaultKind::kCanCorrupt:
      return sim::can::FaultKind::kCorrupt;
    case FaultKind::kCanDuplicate:
      return sim::can::FaultKind::kDuplicate;
    default:
      return sim::can::FaultKind::kDrop;
  }
}

// Every event adds at most one rule: a valid schedule cannot fill the wire.
static_assert(sim::can::SimCanWire::kMaxFaultRules >= sim::kMaxFaultEvents);
static_assert(sim::can::SimCanWire::kMaxFloods >= sim::kMaxConcurrentFloods);

bool in_window(const FaultEvent& e, double t_s) {
  return t_s >= e.time_s - 1e-12 && t_s < e.time_s + e.duration_s - 1e-12;
}

}  // namespace

CpuStall busy_stall(hal::MonotonicClock& clock) {
  return [&clock](std::uint64_t ns) {
    const std::uint64_t t0 = clock.now_ns();
    while (clock.now_ns() - t0 < ns) {
    }
  };
}

std::expected<FaultInjector, std::string> FaultInjector::create(SimBoard& board,
                                                                const sim::FaultSchedule& schedule,
                                                                CpuStall stall) {
  if (auto ok = sim::validate_faults(schedule); !ok) {
    return std::unexpected("fault schedule: " + ok.error());
  }
  for (std::size_t i = 0; i < schedule.events.size(); ++i) {
    const sim::FaultTarget t = sim::target_of(schedule.events[i].kind);
    if (!board.has_can() && (t == sim::FaultTarget::kCan || t == sim::FaultTarget::kIns)) {
      return std::unexpected(fmt::format(
          "faults.event[{}] ({}): needs the simulated CAN wire and INS (the board's CAN is "
          "external)",
          i, sim::to_string(schedule.events[i].kind)));
    }
  }
  if (!stall) {
    stall = [&board](std::uint64_t ns) { board.cpu().stall_next_wake(ns); };
  }
  return FaultInjector(board, schedule, std::move(stall));
}

FaultInjector::FaultInjector(SimBoard& board, sim::FaultSchedule schedule, CpuStall stall)
    : board_(&board), schedule_(std::move(schedule)), stall_(std::move(stall)) {
  order_.reserve(schedule_.events.size());
  for (std::size_t i = 0; i < schedule_.events.size(); ++i) {
    order_.push_back(i);
  }
  std::stable_sort(order_.begin(), order_.end(), [this](std::size_t a, std::size_t b) {
    return schedule_.events[a].time_s < schedule_.events[b].time_s;
  });
  windows_.reserve(schedule_.events.size());
  repeats_.reserve(schedule_.events.size());
  for (const FaultEvent& e : schedule_.events) {
    has_kind_[static_cast<std::size_t>(e.kind)] = true;
  }
}

std::uint64_t FaultInjector::applied_total() const {
  return std::accumulate(applied_.begin(), applied_.end(), std::uint64_t{0});
}

double FaultInjector::next_event_s() const {
  return next_ < order_.size() ? schedule_.events[order_[next_]].time_s
                               : std::numeric_limits<double>::infinity();
}

std::uint64_t FaultInjector::clock_ns_of(double scenario_s) const {
  return board_->epoch_ns() + ns_of(scenario_s);
}

std::string FaultInjector::refused(std::size_t i, const char* why) const {
  return fmt::format("faults.event[{}] ({}): {}", i, sim::describe(schedule_.events[i]), why);
}

std::expected<void, std::string> FaultInjector::before_next_tick() {
  if (!board_->started()) {
    return {};
  }
  return before_tick(board_->scenario_time_s() + sim::inner_period_s(board_->config().scenario));
}

std::expected<void, std::string> FaultInjector::before_tick(double t_next_s) {
  while (next_ < order_.size() && schedule_.events[order_[next_]].time_s <= t_next_s + 1e-12) {
    if (auto ok = start(order_[next_]); !ok) {
      return ok;
    }
    ++next_;
    last_activity_s_ = t_next_s;
  }
  apply_windows(t_next_s);
  for (std::size_t r = 0; r < repeats_.size();) {
    Repeat& rep = repeats_[r];
    const FaultEvent& e = schedule_.events[rep.event];
    const bool over = rep.ticks_left == 0 && !in_window(e, t_next_s);
    if (!over) {
      tick_action(e);
      last_activity_s_ = t_next_s;
    }
    if (over || (rep.ticks_left > 0 && --rep.ticks_left == 0)) {
      repeats_.erase(repeats_.begin() + static_cast<std::ptrdiff_t>(r));
    } else {
      ++r;
    }
  }
  return {};
}

std::expected<void, std::string> FaultInjector::start(std::size_t i) {
  const FaultEvent& e = schedule_.events[i];
  ++applied_[static_cast<std::size_t>(e.kind)];
  psim::SimEncoderSource& enc = board_->encoder_edges();
  switch (e.kind) {
    case FaultKind::kDtgCrc:
    case FaultKind::kDtgGlitch:
    case FaultKind::kDtgAllZero:
    case FaultKind::kDtgAllOne:
    case FaultKind::kDtgRepeat:
    case FaultKind::kDtgDrop:
      board_->dtg_spi().inject(dtg_injection(e.kind), static_cast<int>(e.count));
      return {};
    case FaultKind::kEncoderIllegal:
      enc.inject_illegal(channel_of(e.joint), e.count);
      return {};
    case FaultKind::kEncoderLostEdges:
      enc.drop_edges(channel_of(e.joint), e.count);
      return {};
    case FaultKind::kEncoderIndexMissing:
      enc.suppress_index(channel_of(e.joint), e.count);
      return {};
    case FaultKind::kEncoderGlitch:
    case FaultKind::kEncoderIndexSpurious:
    case FaultKind::kCpuStall:
      repeats_.push_back(Repeat{i, e.count});
      return {};
    case FaultKind::kEncoderStorm:
      repeats_.push_back(Repeat{i, e.duration_s > 0.0 ? 0U : 1U});
      return {};
    case FaultKind::kCanDrop:
    case FaultKind::kCanDelay:
    case FaultKind::kCanCorrupt:
    case FaultKind::kCanDuplicate: {
      const sim::can::FaultRule rule{.kind = wire_kind(e.kind),
                                     .id = e.can_id,
                                     .id_mask = e.can_id_mask,
                                     .count = e.count,
                                     .delay_ns = ns_of(e.delay_s),
                                     .byte_index = e.byte_index,
                                     .xor_mask = e.xor_mask};
      if (!board_->wire().add_fault(rule)) {
        return std::unexpected(refused(i, "the CAN wire refused the rule"));
      }
      return {};
    }
    case FaultKind::kCanFlood: {
      const sim::can::Flood flood{.id = e.can_id,
                                  .period_ns = std::max<std::uint64_t>(1, ns_of(1.0 / e.rate_hz)),
                                  .start_ns = clock_ns_of(e.time_s),
                                  .until_ns = clock_ns_of(e.time_s + e.duration_s),
                                  .e2e = e.e2e != 0};
      if (!board_->wire().start_flood(flood)) {
        return std::unexpected(refused(i, "the CAN wire refused the flood"));
      }
      windows_.push_back(i);
      return {};
    }
    case FaultKind::kCanBusOff:
      board_->gimbal_can().force_bus_off(ns_of(e.duration_s));
      return {};
    case FaultKind::kDtgStuck:
    case FaultKind::kInsSilence:
    case FaultKind::kInsStale:
    case FaultKind::kInsFrozenCounter:
      windows_.push_back(i);
      return {};
  }
  return {};
}

void FaultInjector::tick_action(const FaultEvent& e) {
  psim::SimEncoderSource& enc = board_->encoder_edges();
  switch (e.kind) {
    case FaultKind::kEncoderGlitch:
      enc.inject_glitch(channel_of(e.joint), line_of(e.line), ns_of(e.width_s));
      break;
    case FaultKind::kEncoderIndexSpurious:
      enc.inject_glitch(channel_of(e.joint), psim::SimLine::kIndex, ns_of(e.width_s));
      break;
    case FaultKind::kEncoderStorm:
      enc.inject_storm(channel_of(e.joint), line_of(e.line), e.pulses, ns_of(e.period_s));
      break;
    case FaultKind::kCpuStall:
      stall_(ns_of(e.stall_s));
      break;
    default:
      break;
  }
}

void FaultInjector::apply_windows(double t_s) {
  bool stuck = false;
  bool silent = false;
  bool frozen = false;
  double lag_s = 0.0;
  for (std::size_t w = 0; w < windows_.size();) {
    const FaultEvent& e = schedule_.events[windows_[w]];
    if (t_s >= e.time_s + e.duration_s - 1e-12) {
      windows_.erase(windows_.begin() + static_cast<std::ptrdiff_t>(w));
      continue;
    }
    ++w;
    last_activity_s_ = t_s;
    stuck = stuck || e.kind == FaultKind::kDtgStuck;
    silent = silent || e.kind == FaultKind::kInsSilence;
    frozen = frozen || e.kind == FaultKind::kInsFrozenCounter;
    lag_s = e.kind == FaultKind::kInsStale ? std::max(lag_s, e.age_s) : lag_s;
  }
  // Only the states of kinds the schedule has: a caller's own settings stay as they are.
  auto has = [this](FaultKind k) { return has_kind_[static_cast<std::size_t>(k)]; };
  if (has(FaultKind::kDtgStuck)) {
    board_->dtg_spi().set_stuck(stuck);
  }
  if (has(FaultKind::kInsSilence)) {
    board_->set_ins_silent(silent);
  }
  psim::SimInsNode* ins = board_->ins_node();
  if (ins != nullptr && has(FaultKind::kInsFrozenCounter)) {
    ins->freeze_counters(frozen);
  }
  if (ins != nullptr && has(FaultKind::kInsStale)) {
    ins->set_time_tag_lag_us(static_cast<std::uint64_t>(std::llround(lag_s * 1e6)));
  }
}

}  // namespace gimbal::sim::lockstep
