#include "soak_run.hpp"

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <optional>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/command_messages.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "soak_observe.hpp"

namespace gimbal::soak {

namespace {

constexpr double kAlignEveryS = 0.1;  ///< the host repeats ModeReq = Align while SAFE and quiet

}  // namespace

SoakRunResult run_soak(const SoakRunConfig& config) {
  const auto wall_start = std::chrono::steady_clock::now();
  SoakRunResult result;
  result.seed = config.seed;
  sim::SimConfig c = sim::default_config();
  c.scenario.seed = config.seed;
  c.scenario.duration_s = config.duration_s;
  c.faults = draw_schedule(config.seed, config.duration_s, config.draw);
  result.schedule = c.faults;

  std::optional<InvariantChecker> checker;
  std::optional<Observer> observer;
  TickObservation obs;
  drivers::can::HostTransmitter host_tx;
  double last_align_s = -1e300;
  std::size_t traced_events = 0;
  fw::Mode traced_mode = fw::Mode::kBoot;
  auto trace = [&](double t, const fw::Firmware& f, const sim::lockstep::FaultInjector& faults,
                   const TickObservation& o, const std::vector<Violation>& v, std::uint64_t before,
                   std::uint64_t after) {
    for (; traced_events < faults.schedule().events.size() &&
           faults.schedule().events[traced_events].time_s <= t + 1e-9;
         ++traced_events) {
      std::printf("%10.4f  fault  %s\n", t,
                  sim::describe(faults.schedule().events[traced_events]).c_str());
    }
    if (f.mode() != traced_mode) {
      std::printf("%10.4f  mode   %s (%s)%s%s\n", t, fw::to_string(f.mode()),
                  fw::to_string(f.modes().last_reason()),
                  o.fatal_reason != nullptr ? "; fatal: " : "",
                  o.fatal_reason != nullptr ? o.fatal_reason : "");
      traced_mode = f.mode();
    }
    if (o.align_commanded) {
      std::printf("%10.4f  host   ModeReq = Align\n", t);
    }
    for (std::uint64_t i = before; i < after && i < v.size(); ++i) {
      std::printf("%10.4f  FAIL   %s\n", v[i].t_s, v[i].what.c_str());
    }
  };
  auto hook = [&](double t, const fw::Firmware& f, sim::lockstep::SimBoard& b,
                  const sim::lockstep::FaultInjector& faults) {
    if (!checker) {
      checker.emplace(fatal_limits(f.config()), config.limits);
      observer.emplace(b, config.limits.recovery_s);
    }
    observer->observe(t, f, b, faults, obs);
    obs.align_commanded = false;
    if (f.mode() == fw::Mode::kSafe && obs.quiet && t - last_align_s >= kAlignEveryS - 1e-9) {
      const drivers::can::CmdMode align{.mode_req = static_cast<std::uint32_t>(fw::Mode::kAlign)};
      obs.align_commanded =
          b.host_can().send(drivers::can::to_hal(host_tx.encode_next(align))).has_value();
      last_align_s = t;
      result.align_commands += obs.align_commanded ? 1U : 0U;
    }
    const std::uint64_t before = checker->violation_count();
    checker->check(obs);
    if (config.trace) {
      trace(t, f, faults, obs, checker->violations(), before, checker->violation_count());
    }
  };
  auto out = sim::lockstep::run_closed_loop_through_firmware(c, {}, {}, {}, {}, hook);
  if (!out) {
    result.run_error = out.error();
  } else {
    result.applied = out->faults_applied;
  }
  if (checker) {
    result.violations = checker->violations();
    result.violation_count = checker->violation_count();
    result.stats = checker->stats();
  }
  result.simulated_s = out ? config.duration_s : obs.t_s;
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::string describe_failure(const SoakRunResult& r, double duration_s) {
  std::string s = fmt::format(
      "seed {}: {} violation(s){}; run it again with\n  SOAK_SEED={} SOAK_DURATION_S={} "
      "fault_soak_test --gtest_filter='FaultSoak.*'\n",
      r.seed, r.violation_count, r.run_error.empty() ? "" : ", the run stopped: " + r.run_error,
      r.seed, duration_s);
  for (const Violation& v : r.violations) {
    s += fmt::format("  t = {:.4f} s: {}\n", v.t_s, v.what);
  }
  if (!r.violations.empty()) {
    const double first = r.violations.front().t_s;
    s += fmt::format("  the schedule from {:.1f} s to {:.4f} s:\n", first - 2.0, first);
    for (const sim::FaultEvent& e : r.schedule.events) {
      if (e.time_s >= first - 2.0 && e.time_s <= first) {
        s += "    " + sim::describe(e) + "\n";
      }
    }
  }
  return s;
}

}  // namespace gimbal::soak
