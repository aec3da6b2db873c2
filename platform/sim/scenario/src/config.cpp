#include "gimbal/scenario/config.hpp"

#include <cmath>

namespace gimbal::sim {

SimConfig default_config() {
  SimConfig c;
  apply_derived(c);
  return c;
}

void apply_derived(SimConfig& config) {
  config.estimator.rate_hz = config.scenario.estimator_rate_hz;
  config.estimator.latitude_rad = config.scenario.latitude_rad;
  config.controller.rate_hz = config.scenario.inner_rate_hz;
}

config::GimbalConfig gimbal_part(const SimConfig& config) {
  return config::GimbalConfig{.inner_rate_hz = config.scenario.inner_rate_hz,
                              .estimator_rate_hz = config.scenario.estimator_rate_hz,
                              .latitude_rad = config.scenario.latitude_rad,
                              .plant = config.plant,
                              .estimator = config.estimator,
                              .controller = config.controller,
                              .fusion = config.fusion};
}

ctl::GimbalParams true_plant(const SimConfig& config) {
  ctl::GimbalParams p = config.truth.own_plant ? config.truth.plant : config.plant;
  const double k = config.truth.inertia_scale;
  p.m_a_kg *= k;
  p.m_m_kg *= k;
  p.J_Ga_a_kg_m2 *= k;
  p.J_Gm_m_kg_m2 *= k;
  p.b_a_N_m_s_rad += config.truth.friction_add_a_N_m_s_rad;
  p.b_e_N_m_s_rad += config.truth.friction_add_e_N_m_s_rad;
  return p;
}

double inner_period_s(const ScenarioConfig& s) { return 1.0 / s.inner_rate_hz; }

int inner_steps_per_estimator_step(const ScenarioConfig& s) {
  return static_cast<int>(std::lround(s.inner_rate_hz / s.estimator_rate_hz));
}

}  // namespace gimbal::sim
