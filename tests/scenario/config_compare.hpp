// Field-by-field comparison of two SimConfigs for the config tests: the names of the fields
// that differ (exact comparison, no tolerance). Every field of every struct is listed.
#pragma once

#include <string>
#include <vector>

#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::testing {

struct ConfigDiff {
  std::vector<std::string> differing;
  int compared = 0;
};

#define GIMBAL_FIELD(x)             \
  do {                              \
    ++d.compared;                   \
    if (!(a.x == b.x)) {            \
      d.differing.emplace_back(#x); \
    }                               \
  } while (false)

inline ConfigDiff diff(const SimConfig& a, const SimConfig& b) {
  ConfigDiff d;
  GIMBAL_FIELD(scenario.duration_s);
  GIMBAL_FIELD(scenario.seed);
  GIMBAL_FIELD(scenario.inner_rate_hz);
  GIMBAL_FIELD(scenario.plant_substeps);
  GIMBAL_FIELD(scenario.estimator_rate_hz);
  GIMBAL_FIELD(scenario.latitude_rad);
  GIMBAL_FIELD(scenario.earth_rate_enabled);
  GIMBAL_FIELD(scenario.bias_estimation);
  GIMBAL_FIELD(scenario.output_decimation);
  GIMBAL_FIELD(scenario.initial_psi_m_rad);
  GIMBAL_FIELD(scenario.initial_theta_m_rad);
  GIMBAL_FIELD(scenario.initial_psi_m_rate_rad_s);
  GIMBAL_FIELD(scenario.initial_theta_m_rate_rad_s);
  GIMBAL_FIELD(scenario.motion_preset);
  GIMBAL_FIELD(scenario.motion.roll.offset_rad);
  GIMBAL_FIELD(scenario.motion.roll.terms);
  GIMBAL_FIELD(scenario.motion.pitch.offset_rad);
  GIMBAL_FIELD(scenario.motion.pitch.terms);
  GIMBAL_FIELD(scenario.motion.yaw.offset_rad);
  GIMBAL_FIELD(scenario.motion.yaw.terms);
  GIMBAL_FIELD(scenario.motion.psi_t.offset_rad);
  GIMBAL_FIELD(scenario.motion.psi_t.terms);
  GIMBAL_FIELD(scenario.motion.structural);
  GIMBAL_FIELD(scenario.motion.linear_accel_b_m_s2);
  GIMBAL_FIELD(scenario.motion.linear_accel_terms);
  GIMBAL_FIELD(scenario.motion.r_t_b_b_m);

  GIMBAL_FIELD(sensors.dtg.fixed_bias_rad_s);
  GIMBAL_FIELD(sensors.dtg.draw_fixed_bias);
  GIMBAL_FIELD(sensors.dtg.fixed_bias_sigma_rad_s);
  GIMBAL_FIELD(sensors.dtg.bias_instability_rad_s);
  GIMBAL_FIELD(sensors.dtg.bias_instability_tau_s);
  GIMBAL_FIELD(sensors.dtg.arw_rad_sqrt_s);
  GIMBAL_FIELD(sensors.dtg.scale_factor_error);
  GIMBAL_FIELD(sensors.dtg.quantization_rad_s);
  GIMBAL_FIELD(sensors.ins.rate_hz);
  GIMBAL_FIELD(sensors.ins.latency_s);
  GIMBAL_FIELD(sensors.ins.euler_sigma_rad);
  GIMBAL_FIELD(sensors.ins.euler_error_model);
  GIMBAL_FIELD(sensors.ins.euler_tau_s);
  GIMBAL_FIELD(sensors.ins.rate_fixed_bias_rad_s);
  GIMBAL_FIELD(sensors.ins.draw_rate_fixed_bias);
  GIMBAL_FIELD(sensors.ins.rate_fixed_bias_sigma_rad_s);
  GIMBAL_FIELD(sensors.ins.rate_bias_instability_rad_s);
  GIMBAL_FIELD(sensors.ins.rate_bias_instability_tau_s);
  GIMBAL_FIELD(sensors.ins.rate_arw_rad_sqrt_s);
  GIMBAL_FIELD(sensors.encoders.sigma_rad);
  GIMBAL_FIELD(sensors.encoders.counts_per_rev);

  GIMBAL_FIELD(plant.m_a_kg);
  GIMBAL_FIELD(plant.m_m_kg);
  GIMBAL_FIELD(plant.J_Ga_a_kg_m2);
  GIMBAL_FIELD(plant.J_Gm_m_kg_m2);
  GIMBAL_FIELD(plant.r_a_t_t_m);
  GIMBAL_FIELD(plant.r_Ga_a_a_m);
  GIMBAL_FIELD(plant.r_m_a_a_m);
  GIMBAL_FIELD(plant.r_Gm_m_m_m);
  GIMBAL_FIELD(plant.b_a_N_m_s_rad);
  GIMBAL_FIELD(plant.b_e_N_m_s_rad);
  GIMBAL_FIELD(plant.g_m_s2);

  GIMBAL_FIELD(estimator.rate_hz);
  GIMBAL_FIELD(estimator.earth_rate_enabled);
  GIMBAL_FIELD(estimator.latitude_rad);
  GIMBAL_FIELD(estimator.arw_rad_sqrt_s);
  GIMBAL_FIELD(estimator.bias_instability_rad_s);
  GIMBAL_FIELD(estimator.bias_instability_tau_s);
  GIMBAL_FIELD(estimator.bias_state_tau_s);
  GIMBAL_FIELD(estimator.bias_prior_rad_s);
  GIMBAL_FIELD(estimator.attitude_prior_rad);
  GIMBAL_FIELD(estimator.ins_euler_sigma_rad);
  GIMBAL_FIELD(estimator.encoder_sigma_rad);
  GIMBAL_FIELD(estimator.model_roll_coupling);
  GIMBAL_FIELD(estimator.innovation_gate_nis);

  GIMBAL_FIELD(controller.wn_hz);
  GIMBAL_FIELD(controller.xi);
  GIMBAL_FIELD(controller.rate_hz);
  GIMBAL_FIELD(controller.tau_max_a_N_m);
  GIMBAL_FIELD(controller.tau_max_e_N_m);
  GIMBAL_FIELD(controller.max_elevation_rad);
  GIMBAL_FIELD(controller.anti_windup);
  GIMBAL_FIELD(verdict.max_rejected_fraction);
  GIMBAL_FIELD(verdict.max_attitude_error_rad);
  GIMBAL_FIELD(verdict.fail_on_gimbal_lock);
  return d;
}

#undef GIMBAL_FIELD

inline std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) {
    out += s + " ";
  }
  return out;
}

}  // namespace gimbal::sim::testing
