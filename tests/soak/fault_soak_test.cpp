// The fault soak (docs/firmware/faults.md, "Soak"): random fault
// schedules drawn from seeds, long lock-step runs through the firmware, the invariants of
// soak_invariants.hpp checked at every tick. A failure prints its seed, the violations and the
// schedule before them; SOAK_SEED=N runs that seed alone, exactly as before.
//
// Environment (all optional):
//   SOAK_SEED=N          one seed (with SOAK_DURATION_S, or the preset's duration)
//   SOAK_FIRST_SEED=N    the first of the preset's seeds (default 1)
//   SOAK_SEEDS=N         how many seeds
//   SOAK_DURATION_S=S    simulated seconds per seed
//   SOAK_LONG=1          the long preset (docs/firmware/faults.md has its figures)
//   SOAK_TRACE=1         print every fault, mode change, command and violation as it happens
// Presets: CI seeds 1-24 x 150 s (1 simulated hour, about a minute of wall time in release);
// GIMBAL_TEST_REDUCED (sanitizers) 3 x 20 s; SOAK_LONG seeds 1001-1100 x 600 s (16.7 h).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "soak_run.hpp"

namespace gimbal::soak {
namespace {

struct Plan {
  std::uint64_t first_seed = 1;
  std::uint64_t seeds = 24;
  double duration_s = 150.0;
};

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

/// A positive number from the environment, or fallback; a bad value fails the test.
double env_number(const char* name, double fallback) {
  const char* v = env(name);
  if (v == nullptr) {
    return fallback;
  }
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0' || !(x > 0.0) || x > 1e7) {
    ADD_FAILURE() << name << "=" << v << ": expected a positive number of seconds";
    return fallback;
  }
  return x;
}

/// A positive integer from the environment (at most 2^63 - 1, a config seed), or fallback.
std::uint64_t env_integer(const char* name, std::uint64_t fallback) {
  const char* v = env(name);
  if (v == nullptr) {
    return fallback;
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(v, &end, 10);
  if (end == v || *end != '\0' || *v == '-' || errno != 0 || x == 0 ||
      x > 0x7FFF'FFFF'FFFF'FFFFULL) {
    ADD_FAILURE() << name << "=" << v << ": expected a positive integer";
    return fallback;
  }
  return x;
}

Plan plan_from_env() {
  Plan p;
  if (env("SOAK_LONG") != nullptr) {
    p = {1001, 100, 600.0};
  } else if (env("GIMBAL_TEST_REDUCED") != nullptr) {
    p = {1, 3, 20.0};
  }
  p.first_seed = env_integer("SOAK_FIRST_SEED", p.first_seed);
  p.seeds = env_integer("SOAK_SEEDS", p.seeds);
  p.duration_s = env_number("SOAK_DURATION_S", p.duration_s);
  if (env("SOAK_SEED") != nullptr) {
    p.first_seed = env_integer("SOAK_SEED", 1);
    p.seeds = 1;
  }
  return p;
}

/// What the soak did, for the report.
struct Totals {
  std::uint64_t seeds = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  sim::lockstep::FaultCounts applied{};
  CheckStats checks{};
  std::uint64_t align_commands = 0;
  std::uint64_t failed = 0;

  void add(const SoakRunResult& r) {
    ++seeds;
    simulated_s += r.simulated_s;
    wall_s += r.wall_s;
    for (std::size_t k = 0; k < applied.size(); ++k) {
      applied[k] += r.applied[k];
    }
    checks.ticks += r.stats.ticks;
    checks.safe_entries += r.stats.safe_entries;
    for (std::size_t c = 0; c < checks.safe_by_cause.size(); ++c) {
      checks.safe_by_cause[c] += r.stats.safe_by_cause[c];
    }
    checks.fatal_conditions += r.stats.fatal_conditions;
    checks.recoveries += r.stats.recoveries;
    checks.max_recovery_s = std::max(checks.max_recovery_s, r.stats.max_recovery_s);
    checks.aligned_s += r.stats.aligned_s;
    checks.undetected_ticks += r.stats.undetected_ticks;
    checks.unrecoverable_aligns += r.stats.unrecoverable_aligns;
    checks.outside_envelope_ticks += r.stats.outside_envelope_ticks;
    align_commands += r.align_commands;
    failed += r.ok() ? 0U : 1U;
  }

  void print(const Plan& p) const {
    std::uint64_t events = 0;
    std::string kinds;
    for (std::size_t k = 0; k < applied.size(); ++k) {
      events += applied[k];
      kinds.append(kinds.empty() ? "" : ", ")
          .append(sim::to_string(static_cast<sim::FaultKind>(k)))
          .append(" ")
          .append(std::to_string(applied[k]));
    }
    std::printf(
        "fault soak: seeds %llu..%llu (%llu), %.0f s each: %.3f simulated hours in %.1f s wall "
        "(%.0fx real time); %llu ticks checked, aligned %.0f %% of the time\n"
        "  %llu faults injected: %s\n"
        "  %llu fatal conditions; %llu SAFE entries (DTG %llu, encoders %llu, overrun %llu, "
        "other %llu, none %llu); %llu Align commands, %llu recoveries to STABILIZE (longest "
        "%.0f ms); %llu Aligns owed nothing (a count lost for good: no index); %llu aligned "
        "ticks with an undetected count error; %.1f s with the joints past the stops; %llu seeds "
        "with violations\n",
        static_cast<unsigned long long>(p.first_seed),
        static_cast<unsigned long long>(p.first_seed + p.seeds - 1),
        static_cast<unsigned long long>(seeds), p.duration_s, simulated_s / 3600.0, wall_s,
        simulated_s / std::max(wall_s, 1e-9), static_cast<unsigned long long>(checks.ticks),
        100.0 * checks.aligned_s / std::max(simulated_s, 1e-9),
        static_cast<unsigned long long>(events), kinds.c_str(),
        static_cast<unsigned long long>(checks.fatal_conditions),
        static_cast<unsigned long long>(checks.safe_entries),
        static_cast<unsigned long long>(checks.safe_by_cause[1]),
        static_cast<unsigned long long>(checks.safe_by_cause[2]),
        static_cast<unsigned long long>(checks.safe_by_cause[3]),
        static_cast<unsigned long long>(checks.safe_by_cause[4]),
        static_cast<unsigned long long>(checks.safe_by_cause[0]),
        static_cast<unsigned long long>(align_commands),
        static_cast<unsigned long long>(checks.recoveries), checks.max_recovery_s * 1e3,
        static_cast<unsigned long long>(checks.unrecoverable_aligns),
        static_cast<unsigned long long>(checks.undetected_ticks),
        static_cast<double>(checks.outside_envelope_ticks) * 0.0005,
        static_cast<unsigned long long>(failed));
  }
};

TEST(FaultSoak, RandomSchedulesKeepTheInvariantsAtEveryTick) {
  const Plan p = plan_from_env();
  Totals totals;
  for (std::uint64_t seed = p.first_seed; seed < p.first_seed + p.seeds; ++seed) {
    const SoakRunResult r =
        run_soak({.seed = seed, .duration_s = p.duration_s, .trace = env("SOAK_TRACE") != nullptr});
    totals.add(r);
    if (!r.ok()) {
      ADD_FAILURE() << describe_failure(r, p.duration_s);
    }
  }
  totals.print(p);
  // The soak must have exercised what it checks.
  EXPECT_GT(totals.checks.fatal_conditions, 0U);
  EXPECT_GT(totals.checks.safe_entries, 0U);
  EXPECT_GT(totals.checks.recoveries, 0U);
}

TEST(FaultSoak, ASeedGivesTheSameRunTickForTick) {
  const double d = env("GIMBAL_TEST_REDUCED") != nullptr ? 8.0 : 30.0;
  const SoakRunResult a = run_soak({.seed = 7, .duration_s = d});
  const SoakRunResult b = run_soak({.seed = 7, .duration_s = d});
  EXPECT_EQ(a.schedule, b.schedule);
  EXPECT_EQ(a.applied, b.applied);
  EXPECT_EQ(a.violation_count, b.violation_count);
  ASSERT_EQ(a.violations.size(), b.violations.size());
  for (std::size_t i = 0; i < a.violations.size(); ++i) {
    EXPECT_EQ(a.violations[i].t_s, b.violations[i].t_s);
    EXPECT_EQ(a.violations[i].what, b.violations[i].what);
  }
  EXPECT_EQ(a.stats.ticks, b.stats.ticks);
  EXPECT_EQ(a.stats.safe_entries, b.stats.safe_entries);
  EXPECT_EQ(a.stats.recoveries, b.stats.recoveries);
  EXPECT_EQ(a.align_commands, b.align_commands);
  EXPECT_GT(a.schedule.events.size(), 0U);
}

}  // namespace
}  // namespace gimbal::soak
