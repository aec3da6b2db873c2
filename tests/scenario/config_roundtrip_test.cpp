// to_toml writes every key, and what it writes loads back to the same struct bit for bit.
#include <gtest/gtest.h>

#include "config_compare.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {
namespace {

using testing::diff;
using testing::join;

// Every key set to a value that is not its default (docs/config.md lists them).
constexpr const char* kEveryKeyChanged = R"toml(
[scenario]
duration_s = 30.5
seed = 987654321
inner_rate_hz = 1000
plant_substeps = 4
estimator_rate_hz = 250.0
latitude_deg = -33.3
earth_rate_enabled = false
bias_estimation = false
output_decimation = 7

[scenario.initial]
psi_m_deg = 12.5
theta_m_deg = -7.25
psi_m_rate_deg_s = 0.5
theta_m_rate_deg_s = -0.125

[scenario.motion]
preset = "rough"
r_t_b_b_m = [0.1, -0.2, -0.7]
linear_accel_b_m_s2 = [0.01, 0.02, -0.03]
linear_accel_terms = [
  { amplitude_m_s2 = [0.5, 0.0, 2.0], omega_rad_s = 12.0, phase_rad = 0.3 },
]

[scenario.motion.roll]
offset_deg = 1.0
terms = [ { amplitude_deg = 2.0, omega_rad_s = 0.5, phase_rad = 0.1 } ]

[scenario.motion.pitch]
offset_deg = -2.0
terms = [ { amplitude_deg = 1.0, omega_rad_s = 0.7, phase_rad = 1.0471975511965976 },
          { amplitude_deg = 0.5, omega_rad_s = 3.0, phase_rad = 0.0 } ]

[scenario.motion.yaw]
offset_deg = 45.0
terms = []

[scenario.motion.psi_t]
offset_deg = 10.0
terms = [ { amplitude_deg = 0.2, omega_rad_s = 30.0, phase_rad = 0.7853981633974483 } ]

[scenario.motion.structural]
terms = [ { amplitude_deg = 0.02, omega_rad_s = 90.0, phase_rad = 0.5 } ]

[sensors.dtg]
fixed_bias_deg_h = [-80.0, 120.5]
draw_fixed_bias = true
fixed_bias_sigma_deg_h = 60.0
bias_instability_deg_h = 10.0
bias_instability_tau_s = 300.0
arw_deg_sqrt_h = 0.05
scale_factor_error_ppm = [150.0, -75.0]
quantization_deg_s = 0.001

[sensors.ins]
rate_hz = 50.0
latency_s = 0.012
euler_sigma_deg = [0.02, 0.03, 0.1]
euler_error_model = "gauss_markov"
euler_tau_s = 20.0
rate_fixed_bias_deg_h = [0.5, -0.5, 2.0]
draw_rate_fixed_bias = true
rate_fixed_bias_sigma_deg_h = 0.7
rate_bias_instability_deg_h = 0.3
rate_bias_instability_tau_s = 120.0
rate_arw_deg_sqrt_h = 0.05

[sensors.encoders]
sigma_deg = [0.01, 0.02, 0.03]
counts_per_rev = [65536, 131072, 262144]

[plant]
m_a_kg = 9.5
m_m_kg = 12.0
J_Ga_a_kg_m2 = [[0.3, 0.01, 0.0], [0.01, 0.25, 0.0], [0.0, 0.0, 0.35]]
J_Gm_m_kg_m2 = [[0.1, 0.0, 0.001], [0.0, 0.15, 0.0], [0.001, 0.0, 0.14]]
r_a_t_t_m = [0.0, 0.01, -0.12]
r_Ga_a_a_m = [0.001, 0.002, -0.07]
r_m_a_a_m = [0.0, 0.0, -0.25]
r_Gm_m_m_m = [0.002, -0.001, 0.004]
b_a_N_m_s_rad = 0.6
b_e_N_m_s_rad = 0.4
g_m_s2 = 9.81

[estimator]
earth_rate_enabled = false
arw_deg_sqrt_h = [0.2, 0.1, 0.1]
bias_instability_deg_h = [2.0, 20.0, 20.0]
bias_instability_tau_s = [50.0, 80.0, 80.0]
bias_state_tau_s = [inf, 5000.0, 5000.0]
bias_prior_deg_h = [20.0, 200.0, 200.0]
attitude_prior_deg = [0.5, 0.5, 1.0]
ins_euler_sigma_deg = [0.06, 0.06, 0.25]
encoder_sigma_deg = [0.04, 0.04, 0.04]
model_roll_coupling = false
innovation_gate_nis = 0.0

[controller]
wn_hz = 60.0
xi = 0.7
tau_max_a_N_m = 25.0
tau_max_e_N_m = 18.0
max_elevation_deg = 60.0
anti_windup = false

[verdict]
max_rejected_fraction = 0.5
max_attitude_error_deg = 5.0
fail_on_gimbal_lock = false
)toml";

TEST(ConfigRoundTrip, DefaultsComeBackExactly) {
  const SimConfig d = default_config();
  const std::string text = to_toml(d);
  const auto back = load_config_string(text);
  ASSERT_TRUE(back.has_value()) << back.error() << "\n" << text;
  const auto delta = diff(d, *back);
  EXPECT_TRUE(delta.differing.empty()) << join(delta.differing);
  EXPECT_EQ(to_toml(*back), text);
}

TEST(ConfigRoundTrip, EveryKeyIsWrittenAndComesBackExactly) {
  const auto changed = load_config_string(kEveryKeyChanged);
  ASSERT_TRUE(changed.has_value()) << changed.error();
  // The document changes every field: a key to_toml left out would come back as its
  // default and show in the second comparison.
  const auto from_default = diff(*changed, default_config());
  EXPECT_EQ(static_cast<int>(from_default.differing.size()), from_default.compared);
  const std::string text = to_toml(*changed);
  const auto back = load_config_string(text);
  ASSERT_TRUE(back.has_value()) << back.error() << "\n" << text;
  const auto delta = diff(*changed, *back);
  EXPECT_TRUE(delta.differing.empty()) << join(delta.differing);
  EXPECT_EQ(to_toml(*back), text);
}

TEST(ConfigRoundTrip, WritesValuesInTheirTomlUnitsWithShortDecimals) {
  const std::string text = to_toml(default_config());
  EXPECT_NE(text.find("fixed_bias_deg_h = [100.0, 100.0]"), std::string::npos) << text;
  EXPECT_NE(text.find("arw_deg_sqrt_h = 0.15"), std::string::npos);
  EXPECT_NE(text.find("latitude_deg = 39.9"), std::string::npos);
  EXPECT_NE(text.find("euler_sigma_deg = [0.05, 0.05, 0.2]"), std::string::npos);
  EXPECT_NE(text.find("bias_state_tau_s = [inf, inf, inf]"), std::string::npos);
  EXPECT_NE(text.find("{ amplitude_deg = 0.0001, omega_rad_s = 258.0, phase_rad = 0.0 }"),
            std::string::npos);
}

}  // namespace
}  // namespace gimbal::sim
