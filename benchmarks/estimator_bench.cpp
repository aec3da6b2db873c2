// EKF propagate and update, one call each (docs/performance.md has the figures); argument 0 the
// paper's six states, 1 the nine with the INS's Euler errors (ins_error_model = kGaussMarkov).
#include <benchmark/benchmark.h>

#include "gimbal/estimator/ekf.hpp"

namespace {

using gimbal::est::AttitudeBiasEkf;
using gimbal::est::AttitudeMeasurement;
using gimbal::est::EkfConfig;
using gimbal::est::InsErrorModel;
using gimbal::est::RateIncrement;
using gimbal::est::Vec3;

AttitudeBiasEkf make_filter(const benchmark::State& state) {
  EkfConfig c;
  c.ins_error_model = state.range(0) == 0 ? InsErrorModel::kWhite : InsErrorModel::kGaussMarkov;
  AttitudeBiasEkf ekf;
  (void)ekf.configure(c);
  AttitudeMeasurement z;
  z.roll_rad = 0.01;
  z.joints.theta_m_rad = 0.5;
  (void)ekf.initialize(z);
  return ekf;
}

void BM_EkfPropagate(benchmark::State& state) {
  AttitudeBiasEkf ekf = make_filter(state);
  const RateIncrement inc{Vec3(1e-4, -2e-5, 3e-5), 0.005, 0.5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ekf.propagate(inc));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EkfPropagate)->Arg(0)->Arg(1);

void BM_EkfUpdate(benchmark::State& state) {
  AttitudeBiasEkf ekf = make_filter(state);
  AttitudeMeasurement z;
  z.roll_rad = 0.0101;
  z.joints.theta_m_rad = 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ekf.update(z));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EkfUpdate)->Arg(0)->Arg(1);

void BM_EkfPropagateAndUpdate(benchmark::State& state) {
  AttitudeBiasEkf ekf = make_filter(state);
  const RateIncrement inc{Vec3(1e-4, -2e-5, 3e-5), 0.005, 0.5};
  AttitudeMeasurement z;
  z.roll_rad = 0.0101;
  z.joints.theta_m_rad = 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ekf.propagate(inc));
    benchmark::DoNotOptimize(ekf.update(z));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EkfPropagateAndUpdate)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
