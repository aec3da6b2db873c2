// One Stabilizer::step() at the default design (100 Hz, xi 0.8, 2 kHz), unsaturated.
#include <benchmark/benchmark.h>

#include "gimbal/control/stabilizer.hpp"

namespace {

void BM_StabilizerStep(benchmark::State& state) {
  gimbal::ctl::Stabilizer stab;
  if (stab.configure(gimbal::ctl::StabilizerConfig{},
                     gimbal::ctl::linearize_at_paper_point(gimbal::ctl::GimbalParams{})) !=
      gimbal::ctl::StabilizerStatus::kOk) {
    state.SkipWithError("configure failed");
    return;
  }
  gimbal::ctl::StabilizerInput in;
  in.theta_m_rad = 0.2;
  in.psi_m_rate_rad_s = 0.01;
  in.theta_m_rate_rad_s = -0.01;
  double sign = 1.0;
  for (auto _ : state) {
    in.r_m_rad_s = 1e-4 * sign;  // alternate so the integrators stay bounded
    in.q_m_rad_s = -1e-4 * sign;
    sign = -sign;
    benchmark::DoNotOptimize(in);
    gimbal::ctl::StabilizerOutput out = stab.step(in);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_StabilizerStep);

}  // namespace

BENCHMARK_MAIN();
