// One estimator period of the FusionEstimator: propagate one step (stored in the history),
// then fuse an INS attitude valid `delay` steps before it (rollback to that step, fuse,
// replay the steps after it). delay 0 is the no-latency case (no replay); 4 steps is 20 ms at
// 200 Hz (docs/firmware/estimation.md has the figures).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "gimbal/firmware/estimation/fusion_estimator.hpp"

namespace {

using gimbal::est::JointAngles;
using gimbal::est::RateIncrement;
using gimbal::est::Vec3;
using gimbal::fw::FusionConfig;
using gimbal::fw::FusionEstimator;
using gimbal::fw::InsAttitude;

constexpr std::uint64_t kPeriod_ns = 5'000'000;

FusionEstimator g_fusion;  // about 65 kB: static, as on the board

void BM_FusionPeriod(benchmark::State& state) {
  const auto delay = static_cast<std::uint64_t>(state.range(0));
  FusionConfig c;
  c.history_steps = 32;
  (void)g_fusion.configure(gimbal::est::EkfConfig{}, c);
  const JointAngles enc{0.1, -0.2, 0.5};
  (void)g_fusion.align(0, InsAttitude{0.01, 0.0, 0.3}, enc);
  const RateIncrement inc{Vec3(1e-5, -2e-6, 3e-6), 0.005, 0.5};
  std::uint64_t t_ns = 0;
  for (std::uint64_t k = 0; k < 40; ++k) {  // fill the history
    t_ns += kPeriod_ns;
    (void)g_fusion.propagate(t_ns, inc, enc);
  }
  for (auto _ : state) {
    t_ns += kPeriod_ns;
    benchmark::DoNotOptimize(g_fusion.propagate(t_ns, inc, enc));
    benchmark::DoNotOptimize(g_fusion.fuse(t_ns - delay * kPeriod_ns, InsAttitude{0.01, 0.0, 0.3}));
    benchmark::ClobberMemory();
  }
  state.counters["replayed_steps_per_period"] = benchmark::Counter(
      static_cast<double>(g_fusion.counters().replayed_steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FusionPeriod)->Arg(0)->Arg(1)->Arg(4)->Arg(16)->Arg(31);

}  // namespace

BENCHMARK_MAIN();
