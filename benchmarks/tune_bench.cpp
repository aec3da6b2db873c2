// tools/tune: identification and fit of a 60-s, 2-kHz tuning record (the figure to reach: under
// 1 s). The record is the two-mass axis of tests/tune (150-Hz mode) under a random binary
// torque with white noise on the rate; the capture's reading is not in it (the tuning frames'
// reader comes with gimbal-tune identify).
#include <benchmark/benchmark.h>

#include "../tests/tune/tune_simulation.hpp"
#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/plant_fit.hpp"

namespace {

namespace t = gimbal::tune;

struct Record {
  std::vector<double> torque;
  std::vector<double> rate;
};

const Record& two_mass_record() {
  static const Record r = [] {
    Record out;
    out.torque = t::test::random_binary(t::test::kRecord, 0.5, 7);
    const t::test::TwoMass m{};
    out.rate = t::test::plus(t::test::simulate_two_mass(out.torque, m),
                             t::test::white_noise(t::test::kRecord, 1e-4, 8));
    return out;
  }();
  return r;
}

void BM_IdentifyAndFit60s(benchmark::State& state) {
  const Record& r = two_mass_record();
  std::size_t resonances = 0;
  for (auto _ : state) {
    auto h = t::estimate_h1(r.torque, r.rate, t::test::kFs);
    auto fit = t::fit_plant(*h);
    benchmark::DoNotOptimize(fit);
    resonances = fit ? fit->resonances.size() : 0;
  }
  state.counters["resonances"] = static_cast<double>(resonances);
}
BENCHMARK(BM_IdentifyAndFit60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
