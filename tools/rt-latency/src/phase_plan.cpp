#include "gimbal/tools/rt_latency/phase_plan.hpp"

#include <fmt/format.h>

#include "gimbal/estimator/units.hpp"

namespace gimbal::tools::rt_latency {

namespace {
constexpr std::uint64_t kUsPerS = 1'000'000;
using est::units::kNsPerS;
constexpr std::uint64_t kNsPerUs = 1'000;
}  // namespace

std::expected<PhasePlan, std::string> PhasePlan::make(std::uint64_t period_us,
                                                      std::int64_t scheduler_phase_us,
                                                      std::int64_t cyclictest_phase_us) {
  if (period_us == 0 || kUsPerS % period_us != 0) {
    return std::unexpected(fmt::format(
        "a period of {} us does not divide one second (the two grids start on whole seconds)",
        period_us));
  }
  Phases p;
  p.scheduler_us =
      scheduler_phase_us < 0 ? period_us / 4 : static_cast<std::uint64_t>(scheduler_phase_us);
  p.cyclictest_us =
      cyclictest_phase_us < 0 ? period_us * 3 / 4 : static_cast<std::uint64_t>(cyclictest_phase_us);
  for (const std::uint64_t phase : {p.scheduler_us, p.cyclictest_us}) {
    if (phase >= period_us) {
      return std::unexpected(
          fmt::format("a phase of {} us is not below the period ({} us)", phase, period_us));
    }
  }
  if (p.scheduler_us == p.cyclictest_us) {
    return std::unexpected(fmt::format(
        "both phases are {} us: the two threads would wake together and delay each other",
        p.scheduler_us));
  }
  return PhasePlan(period_us, p);
}

Phases PhasePlan::for_round(unsigned round) const {
  return round % 2 == 0 ? base_ : Phases{base_.cyclictest_us, base_.scheduler_us};
}

std::uint64_t PhasePlan::first_deadline_ns(unsigned round, std::uint64_t now_ns) const {
  const std::uint64_t second = now_ns / kNsPerS + (now_ns % kNsPerS > 900'000'000 ? 2 : 1);
  return second * kNsPerS + (for_round(round).scheduler_us + period_us_) * kNsPerUs;
}

}  // namespace gimbal::tools::rt_latency
