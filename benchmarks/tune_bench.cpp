// tools/tune: identification and fit of a 60-s, 2-kHz tuning record (the figure to reach: under
// 1 s). The record is the two-mass axis of tests/tune (150-Hz mode) under a random binary
// torque with white noise on the rate: the math alone (BM_IdentifyAndFit60s), and what
// `gimbal-tune identify` does with it as a candump capture of 120 000 GMB_TuneSampleEl frames:
// read, checked, gathered, identified and fitted (BM_IdentifyCapture60s).
#include <benchmark/benchmark.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sstream>
#include <string>

#include "../tests/tune/tune_simulation.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/tune_messages.hpp"
#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/plant_fit.hpp"
#include "identify.hpp"
#include "tune_capture.hpp"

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

/// The record as a candump log: the excitation is the torque (no loop), at 2 kHz.
const std::string& two_mass_capture() {
  static const std::string text = [] {
    namespace can = gimbal::drivers::can;
    const Record& r = two_mass_record();
    std::string out;
    out.reserve(r.torque.size() * 40);
    for (std::size_t k = 0; k < r.torque.size(); ++k) {
      can::TuneSampleEl m;
      m.excitation_N_m = r.torque[k];
      m.torque_N_m = r.torque[k];
      m.gyro_rate_rad_s = r.rate[k];
      const can::RawFrame f = can::encode(m, static_cast<std::uint8_t>(k % 15));
      const std::uint64_t us = 1'000'000 + 500 * k;
      out += fmt::format("({}.{:06}) can0 191#{:02X}\n", us / 1'000'000, us % 1'000'000,
                         fmt::join(f.data, ""));
    }
    return out;
  }();
  return text;
}

void BM_IdentifyCapture60s(benchmark::State& state) {
  const std::string& text = two_mass_capture();
  std::size_t resonances = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    auto capture = gimbal::tunecli::read_tune_capture(in);
    auto id = gimbal::tunecli::identify_run(capture->runs.front(), {});
    benchmark::DoNotOptimize(id);
    resonances = id ? id->fit.resonances.size() : 0;
  }
  state.counters["resonances"] = static_cast<double>(resonances);
  state.counters["lines"] = static_cast<double>(two_mass_record().torque.size());
}
BENCHMARK(BM_IdentifyCapture60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
