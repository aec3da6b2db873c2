// One whole closed-loop scenario (the paper's, 120 s simulated, one core), and one inner-loop
// step's share of it. docs/performance.md has the figures and the command.
#include <benchmark/benchmark.h>

#include "gimbal/closed_loop/closed_loop.hpp"

namespace {

void BM_PaperScenario120s(benchmark::State& state) {
  gimbal::sim::SimConfig c = gimbal::sim::default_config();
  c.scenario.bias_estimation = state.range(0) != 0;
  for (auto _ : state) {
    auto r = gimbal::sim::closed_loop::run_closed_loop(c);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->summary.los_drift_total_deg);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      120.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperScenario120s)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
