// Cost of the plant: one accelerations() call and one RK4 step (four calls) at the inner-loop
// step, on a moving base, with the project's default parameters.
#include <benchmark/benchmark.h>

#include "gimbal/estimator/rotation.hpp"
#include "gimbal/plant/integrator.hpp"

namespace {

using gimbal::sim::plant::BaseMotion;
using gimbal::sim::plant::GimbalDynamics;
using gimbal::sim::plant::GimbalState;
using gimbal::sim::plant::JointTorques;

BaseMotion moving_base() {
  BaseMotion b;
  b.C_n_t = gimbal::est::R3(0.4) * gimbal::est::R2(0.05) * gimbal::est::R1(-0.03);
  b.w_t_0_t_rad_s = Eigen::Vector3d(0.02, -0.03, 0.5);
  b.alpha_t_0_t_rad_s2 = Eigen::Vector3d(0.3, 0.1, -0.2);
  b.a_t_0_t_m_s2 = Eigen::Vector3d(0.5, -0.2, 0.1);
  return b;
}

void BM_Accelerations(benchmark::State& state) {
  const GimbalDynamics dyn(gimbal::ctl::GimbalParams{});
  const BaseMotion base = moving_base();
  GimbalState s{0.3, 0.2, 1.0, 0.7};
  const JointTorques u{0.4, -0.2};
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    const auto qdd = dyn.accelerations(s, base, u);
    benchmark::DoNotOptimize(qdd);
  }
}
BENCHMARK(BM_Accelerations);

void BM_Rk4Step(benchmark::State& state) {
  const GimbalDynamics dyn(gimbal::ctl::GimbalParams{});
  const BaseMotion base = moving_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  GimbalState s{0.3, 0.2, 1.0, 0.7};
  const JointTorques u{0.4, -0.2};
  double t_s = 0.0;
  constexpr double h_s = 1.0 / 2000.0;
  for (auto _ : state) {
    s = gimbal::sim::plant::rk4_step(dyn, s, t_s, h_s, u, base_at);
    t_s += h_s;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Rk4Step);

}  // namespace

BENCHMARK_MAIN();
