#include "soak_schedule.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "gimbal/scenario/random.hpp"

namespace gimbal::soak {

namespace {

using sim::FaultEvent;
using sim::FaultKind;

// Random streams of the soak (sim::Rng keys them by seed and stream): episodes, and one per
// event so that draw_event() stands alone.
constexpr std::uint64_t kEpisodeStream = 0x5000;
constexpr std::uint64_t kEventStreamBase = 0x6000'0000;

constexpr double kInnerPeriodS = 0.0005;  // the soak's 2-kHz scenario
constexpr double kInsPeriodS = 0.005;     // its 200-Hz INS

class Draw {
 public:
  Draw(std::uint64_t seed, std::uint64_t stream) : rng_(seed, stream) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * rng_.uniform(); }
  /// Uniform in [lo, hi], on a grid of step (short decimals in a report or a TOML file).
  double uniform(double lo, double hi, double step) {
    return std::clamp(snap(uniform(lo, hi), step), lo, hi);
  }
  /// x to the nearest multiple of step (1e-4, ...), as the double nearest that decimal.
  static double snap(double x, double step) {
    const double per_unit = std::round(1.0 / step);
    return std::round(x * per_unit) / per_unit;
  }
  std::uint32_t integer(std::uint32_t lo, std::uint32_t hi) {  // [lo, hi]
    const auto span = static_cast<double>(hi - lo + 1U);
    return lo + std::min(hi - lo, static_cast<std::uint32_t>(rng_.uniform() * span));
  }
  bool chance(double p) { return rng_.uniform() < p; }
  template <class T, std::size_t N>
  T pick(const std::array<T, N>& a) {
    return a[integer(0, static_cast<std::uint32_t>(N - 1))];
  }

 private:
  sim::Rng rng_;
};

constexpr std::array<sim::FaultJoint, 3> kFaultJoints = {
    sim::FaultJoint::kBase, sim::FaultJoint::kAzimuth, sim::FaultJoint::kElevation};
constexpr std::array<sim::FaultLine, 2> kAb = {sim::FaultLine::kA, sim::FaultLine::kB};
constexpr std::array<std::uint16_t, 4> kInsIds = {0x100, 0x101, 0x102, 0x103};
constexpr std::array<std::uint16_t, 4> kFloodIds = {0x000, 0x100, 0x120, 0x121};

/// Bad DTG frames in a row: mostly a few, often around the driver's reset (5), sometimes past
/// the fatal count (10).
std::uint32_t dtg_run(Draw& d) {
  if (d.chance(0.6)) {
    return d.integer(1, 4);
  }
  return d.chance(0.6) ? d.integer(5, 9) : d.integer(10, 20);
}

void draw_can_target(Draw& d, FaultEvent& e) {
  e.can_id = d.pick(kInsIds);
  e.can_id_mask = d.chance(0.2) ? 0x7FC : 0x7FF;  // 0x7FC: every INS frame
}

void draw_cpu_stall(Draw& d, FaultEvent& e) {
  const double u = d.uniform(0.0, 1.0);
  if (u < 0.4) {  // a few late ticks
    e.stall_s = d.uniform(0.2e-3, 3e-3, 1e-5);
    e.count = d.integer(1, 5);
  } else if (u < 0.75) {  // an overrunning loop: around and far past the fatal run of 10
    e.stall_s = d.uniform(0.6e-3, 3e-3, 1e-5);
    e.count = d.chance(0.3) ? d.integer(5, 12) : d.integer(10, 400);
  } else {  // a long freeze
    e.stall_s = d.uniform(10e-3, 200e-3, 1e-5);
    e.count = d.integer(1, 3);
  }
}

/// When the event's own action is over, at the latest (for the next episode's start).
double effect_end_s(const FaultEvent& e) {
  switch (sim::target_of(e.kind)) {
    case sim::FaultTarget::kCpu:
      return e.time_s + e.count * (e.stall_s + kInnerPeriodS);
    case sim::FaultTarget::kCan:
      return e.time_s + std::max(e.duration_s, e.count * kInsPeriodS + e.delay_s);
    default:
      return e.time_s + std::max(e.duration_s, e.count * kInnerPeriodS);
  }
}

}  // namespace

FaultEvent draw_event(FaultKind kind, double time_s, std::uint64_t seed, std::uint64_t index) {
  Draw d(seed, kEventStreamBase + index);
  FaultEvent e;
  e.time_s = time_s;
  e.kind = kind;
  switch (kind) {
    case FaultKind::kDtgCrc:
    case FaultKind::kDtgGlitch:
    case FaultKind::kDtgAllZero:
    case FaultKind::kDtgAllOne:
    case FaultKind::kDtgRepeat:
      e.count = dtg_run(d);
      break;
    case FaultKind::kDtgDrop:
      e.count = d.integer(1, 5);
      break;
    case FaultKind::kDtgStuck:
      e.duration_s = d.uniform(1e-3, 20e-3, 1e-4);
      break;
    case FaultKind::kEncoderGlitch:
      e.joint = d.pick(kFaultJoints);
      e.line = d.pick(kAb);
      e.width_s = d.uniform(0.3e-6, 5e-6, 1e-8);
      e.count = d.integer(1, 5);
      break;
    case FaultKind::kEncoderIllegal:
    case FaultKind::kEncoderLostEdges:
      e.joint = d.pick(kFaultJoints);
      e.count = d.integer(1, kind == FaultKind::kEncoderIllegal ? 3 : 4);
      break;
    case FaultKind::kEncoderStorm: {
      e.joint = d.pick(kFaultJoints);
      e.line = d.pick(kAb);
      e.pulses = d.integer(100, 500);
      e.period_s = d.uniform(1e-6, 2e-6, 1e-8);
      const double u = d.uniform(0.0, 1.0);
      e.duration_s =
          u < 0.5 ? 0.0 : (u < 0.8 ? d.uniform(1e-3, 9e-3, 1e-4) : d.uniform(10e-3, 30e-3, 1e-4));
      break;
    }
    case FaultKind::kEncoderIndexSpurious:
      e.joint = d.pick(kFaultJoints);
      e.width_s = d.uniform(1e-6, 5e-6, 1e-8);
      e.count = d.integer(1, 3);
      break;
    case FaultKind::kEncoderIndexMissing:
      e.joint = d.pick(kFaultJoints);
      e.count = d.integer(1, 3);
      break;
    case FaultKind::kCanDrop:
      draw_can_target(d, e);
      e.count = d.integer(1, 50);
      break;
    case FaultKind::kCanDelay:
      draw_can_target(d, e);
      e.count = d.integer(1, 10);
      e.delay_s = d.uniform(1e-3, 100e-3, 1e-5);
      break;
    case FaultKind::kCanCorrupt:
      draw_can_target(d, e);
      e.count = d.integer(1, 10);
      e.byte_index = static_cast<std::uint8_t>(d.integer(0, 7));
      e.xor_mask = static_cast<std::uint8_t>(d.integer(1, 255));
      break;
    case FaultKind::kCanDuplicate:
      draw_can_target(d, e);
      e.count = d.integer(1, 10);
      break;
    case FaultKind::kCanFlood:
      e.can_id = d.pick(kFloodIds);
      e.rate_hz = d.uniform(100.0, 8000.0, 1.0);
      e.duration_s = d.uniform(10e-3, 500e-3, 1e-4);
      break;
    case FaultKind::kCanBusOff:
      e.duration_s = d.uniform(0.0, 1.0, 1e-4);
      break;
    case FaultKind::kInsSilence:
      e.duration_s = d.uniform(50e-3, 2.0, 1e-4);
      break;
    case FaultKind::kInsStale:
      e.duration_s = d.uniform(50e-3, 1.0, 1e-4);
      e.age_s = d.uniform(10e-3, 200e-3, 1e-4);
      break;
    case FaultKind::kInsFrozenCounter:
      e.duration_s = d.uniform(20e-3, 500e-3, 1e-4);
      break;
    case FaultKind::kCpuStall:
      draw_cpu_stall(d, e);
      break;
  }
  return e;
}

bool loses_count(FaultKind kind) {
  return kind == FaultKind::kEncoderIllegal || kind == FaultKind::kEncoderLostEdges ||
         kind == FaultKind::kEncoderStorm;
}

sim::FaultSchedule draw_schedule(std::uint64_t seed, double duration_s, const ScheduleDraw& draw) {
  Draw d(seed, kEpisodeStream);
  sim::FaultSchedule s;
  double t = Draw::snap(draw.start_s, 1e-4);
  while (t < duration_s - draw.end_margin_s && s.events.size() + 3 <= sim::kMaxFaultEvents) {
    const std::uint32_t faults = d.chance(draw.cluster_p) ? d.integer(2, 3) : 1U;
    double end = t;
    for (std::uint32_t i = 0; i < faults; ++i) {
      auto kind = FaultKind::kDtgCrc;
      do {
        kind = static_cast<FaultKind>(
            d.integer(0, static_cast<std::uint32_t>(sim::kFaultKindCount - 1)));
      } while (loses_count(kind) && t < draw.count_losing_from * duration_s);
      const double at = Draw::snap(i == 0 ? t : t + d.uniform(0.0, 0.05), 1e-4);
      const FaultEvent e = draw_event(kind, at, seed, s.events.size());
      end = std::max(end, effect_end_s(e));
      s.events.push_back(e);
    }
    t = Draw::snap(end + d.uniform(0.5, 1.5) * draw.mean_gap_s, 1e-4);
  }
  std::stable_sort(s.events.begin(), s.events.end(),
                   [](const FaultEvent& a, const FaultEvent& b) { return a.time_s < b.time_s; });
  return s;
}

}  // namespace gimbal::soak
