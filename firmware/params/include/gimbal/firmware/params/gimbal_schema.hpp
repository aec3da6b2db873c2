// The TOML keys of the gimbal's own sections: what the board reads and gimbal-sim reads too.
// Each visit_*() walks its keys once, with the field, its unit (TOML value * unit = struct
// value) and its valid range; the host's reader, writer and range validator
// (platform/config: toml_reader.hpp, toml_writer.hpp, range_validator.hpp) and the firmware's
// parameter table (param_table.hpp) are visitors of the walk, so none can disagree about a
// key. The scenario's schema (platform/sim/scenario) calls these for its gimbal sections.
// Portable: templates over the visitor and the structs, no strings, no heap.
// v.live(fn): the keys fn visits may change while the loop runs (GMB_ParamReq set in any
// mode); every other key only in CAGE or SAFE (docs/firmware/parameters.md).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/firmware/params/config_range.hpp"

namespace gimbal::config {

/// [fusion] history_steps at most (fw::kMaxHistorySteps, the estimator's ring).
inline constexpr std::uint32_t kMaxFusionHistorySteps = 64;

// The limits of docs/config.md, "Limits", in the TOML units.
inline constexpr double kMaxRate_hz = 1e5;  // 10 us steps
inline constexpr double kMaxGimbalLever_m = 10.0;
inline constexpr double kMinMass_kg = 0.01;
inline constexpr double kMaxMass_kg = 1e4;
inline constexpr double kMaxDamping_N_m_s_rad = 1e4;
inline constexpr double kMaxGravity_m_s2 = 100.0;
inline constexpr double kMaxBias_deg_h = 1e5;  // 28 deg/s
inline constexpr double kMaxArw_deg_sqrt_h = 1e3;
inline constexpr double kMaxTau_s = 1e7;           // 116 days
inline constexpr double kMinInertia_kg_m2 = 1e-6;  // principal moments
inline constexpr double kMaxInertia_kg_m2 = 1e4;
inline constexpr double kMaxEulerSigma_deg = 90.0;
inline constexpr double kMaxEncoderSigma_deg = 10.0;
inline constexpr double kMaxBiasPrior_deg_h = 1e6;
inline constexpr double kMaxAttitudePrior_deg = 180.0;
inline constexpr double kMaxNisGate = 1e6;
inline constexpr double kMaxDampingRatio = 100.0;
inline constexpr double kMaxTorque_N_m = 1e4;

inline constexpr Range kBias = sane(kAny, -kMaxBias_deg_h, kMaxBias_deg_h);
inline constexpr Range kBiasSigma = at_most(kNonNegative, kMaxBias_deg_h);
inline constexpr Range kTau = at_most(kPositive, kMaxTau_s);
inline constexpr Range kArw = at_most(kNonNegative, kMaxArw_deg_sqrt_h);

// Units: TOML value * unit = struct value.
inline constexpr double kOne = 1.0;
inline constexpr double kDeg = est::units::kDeg;
inline constexpr double kDegH = est::units::kDegPerHour;
inline constexpr double kDegSqrtH = est::units::kDegPerSqrtHour;

/// The keys of [scenario] that are the simulated world's, read by gimbal-sim's reader only;
/// the rest of [scenario] (visit_loop_rates) is the gimbal's.
inline constexpr std::array<std::string_view, 8> kWorldScenarioKeys = {
    "duration_s",        "seed",    "plant_substeps", "earth_rate_enabled", "bias_estimation",
    "output_decimation", "initial", "motion"};
/// The top-level sections that are the simulated world's.
inline constexpr std::array<std::string_view, 4> kWorldSections = {"sensors", "verdict", "truth",
                                                                   "faults"};
/// The top-level sections of the gimbal-fw process (tools/fw_config), which gimbal-sim's reader
/// leaves alone, so that one file configures both programs.
inline constexpr std::array<std::string_view, 3> kHostSections = {"firmware", "realtime", "board"};
/// The top-level sections of the host tools, which gimbal-sim's and gimbal-fw's readers leave:
/// [accuracy] is gimbal-tune report's specification.
inline constexpr std::array<std::string_view, 1> kToolSections = {"accuracy"};

/// The loop's rates and the site's latitude, in [scenario].
template <class V, class D>
void visit_loop_rates(V& v, D& inner_rate_hz, D& estimator_rate_hz, D& latitude_rad) {
  v.number("inner_rate_hz", inner_rate_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("estimator_rate_hz", estimator_rate_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("latitude_deg", latitude_rad, kDeg, closed(-90.0, 90.0));
}

template <class V, class P>
void visit_plant(V& v, P& p) {
  constexpr Range kMass = sane(kPositive, kMinMass_kg, kMaxMass_kg);
  constexpr Range kLever = sane(kAny, -kMaxGimbalLever_m, kMaxGimbalLever_m);
  constexpr Range kDamping = at_most(kNonNegative, kMaxDamping_N_m_s_rad);
  v.number("m_a_kg", p.m_a_kg, kOne, kMass);
  v.number("m_m_kg", p.m_m_kg, kOne, kMass);
  // Principal moments in [kMinInertia_kg_m2, kMaxInertia_kg_m2] (check_gimbal_rules()).
  v.matrix3("J_Ga_a_kg_m2", p.J_Ga_a_kg_m2, kOne);
  v.matrix3("J_Gm_m_kg_m2", p.J_Gm_m_kg_m2, kOne);
  v.vector("r_a_t_t_m", p.r_a_t_t_m, kOne, kLever);
  v.vector("r_Ga_a_a_m", p.r_Ga_a_a_m, kOne, kLever);
  v.vector("r_m_a_a_m", p.r_m_a_a_m, kOne, kLever);
  v.vector("r_Gm_m_m_m", p.r_Gm_m_m_m, kOne, kLever);
  v.number("b_a_N_m_s_rad", p.b_a_N_m_s_rad, kOne, kDamping);
  v.number("b_e_N_m_s_rad", p.b_e_N_m_s_rad, kOne, kDamping);
  v.number("g_m_s2", p.g_m_s2, kOne, at_most(kNonNegative, kMaxGravity_m_s2));
}

inline constexpr std::array<Choice<est::InsErrorModel>, 2> kInsErrorModels = {
    Choice<est::InsErrorModel>{"white", est::InsErrorModel::kWhite},
    Choice<est::InsErrorModel>{"gauss_markov", est::InsErrorModel::kGaussMarkov}};

template <class V, class E>
void visit_estimator(V& v, E& e) {
  v.boolean("earth_rate_enabled", e.earth_rate_enabled);
  // The noise model and the gate act from the next step on: live.
  v.live([&] {
    v.vector("arw_deg_sqrt_h", e.arw_rad_sqrt_s, kDegSqrtH, kArw);
    v.vector("bias_instability_deg_h", e.bias_instability_rad_s, kDegH, kBiasSigma);
    v.vector("bias_instability_tau_s", e.bias_instability_tau_s, kOne, kTau);
  });
  v.vector("bias_state_tau_s", e.bias_state_tau_s, kOne, kPositiveOrInf);
  v.vector("bias_prior_deg_h", e.bias_prior_rad_s, kDegH, at_most(kPositive, kMaxBiasPrior_deg_h));
  v.vector("attitude_prior_deg", e.attitude_prior_rad, kDeg,
           at_most(kPositive, kMaxAttitudePrior_deg));
  v.live([&] {
    v.vector("ins_euler_sigma_deg", e.ins_euler_sigma_rad, kDeg,
             at_most(kPositive, kMaxEulerSigma_deg));
    v.vector("encoder_sigma_deg", e.encoder_sigma_rad, kDeg,
             at_most(kPositive, kMaxEncoderSigma_deg));
    // The INS error model (docs/estimator.md, "A correlated INS"): a change of the model
    // starts the INS-error states from their prior.
    v.choice("ins_error_model", e.ins_error_model,
             std::span<const Choice<est::InsErrorModel>>(kInsErrorModels));
    // Lower limits: a time constant below 1 ms, or a white part below 1e-4 deg, would bring back
    // the singular covariance the white part is there to prevent (docs/estimator.md).
    v.vector("ins_error_tau_s", e.ins_error_tau_s, kOne, sane(kPositive, 1e-3, kMaxTau_s));
    v.vector("ins_euler_white_sigma_deg", e.ins_euler_white_sigma_rad, kDeg,
             sane(kPositive, 1e-4, kMaxEulerSigma_deg));
  });
  v.boolean("model_roll_coupling", e.model_roll_coupling);
  v.live([&] {
    v.number("innovation_gate_nis", e.innovation_gate_nis, kOne,
             at_most(kNonNegative, kMaxNisGate));
    // The bias warm start's model (docs/estimator.md, "Warm start"): read at the next start.
    v.vector("warm_start_repeatability_deg_h", e.warm_start.repeatability_rad_s, kDegH, kBiasSigma);
    v.vector("warm_start_temperature_deg_h_per_k", e.warm_start.temperature_rad_s_per_k, kDegH,
             kBiasSigma);
    v.number("warm_start_max_age_s", e.warm_start.max_age_s, kOne, kTau);
  });
}

template <class V, class N>
void visit_notch(V& v, N& n) {
  constexpr Range kDepth{0.0, 80.0, true, false, false};
  // And below 0.45 x inner_rate_hz, with a damping ratio <= 1 (check_gimbal_rules()).
  v.number("center_hz", n.center_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("bandwidth_hz", n.bandwidth_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("depth_db", n.depth_db, kOne, kDepth);
}

template <class V, class C>
void visit_controller(V& v, C& c) {
  // The PI gains (both of an axis come from its wn and xi) and the torque limits: live.
  v.live([&] {
    v.number("wn_hz", c.wn_hz, kOne, kPositive);
    v.number("wn_azimuth_hz", c.wn_a_hz, kOne, kNonNegative);  // 0: wn_hz
    v.number("wn_elevation_hz", c.wn_e_hz, kOne, kNonNegative);
    v.number("xi", c.xi, kOne, at_most(kPositive, kMaxDampingRatio));
    v.number("tau_max_a_N_m", c.tau_max_a_N_m, kOne, at_most(kPositive, kMaxTorque_N_m));
    v.number("tau_max_e_N_m", c.tau_max_e_N_m, kOne, at_most(kPositive, kMaxTorque_N_m));
  });
  v.number("max_elevation_deg", c.max_elevation_rad, kDeg, open(0.0, 90.0));
  v.boolean("anti_windup", c.anti_windup);
  v.fixed_table_array("notch_azimuth", c.notch_a, c.notch_count_a,
                      [](auto& ev, auto& n) { visit_notch(ev, n); });
  v.fixed_table_array("notch_elevation", c.notch_e, c.notch_count_e,
                      [](auto& ev, auto& n) { visit_notch(ev, n); });
}

/// [plant], [estimator], [fusion] and [controller], in the order the writers emit them.
template <class V, class P, class E, class F, class C>
void visit_gimbal_sections(V& v, P& plant, E& estimator, F& fusion, C& controller) {
  v.section("plant", [&] { visit_plant(v, plant); });
  v.section("estimator", [&] { visit_estimator(v, estimator); });
  v.section("fusion", [&] {
    v.boolean("latency_compensation", fusion.latency_compensation);
    v.integer("history_steps", fusion.history_steps, std::int64_t{1},
              std::int64_t{kMaxFusionHistorySteps});
  });
  v.section("controller", [&] { visit_controller(v, controller); });
}

/// Every key of a GimbalConfig (gimbal_config.hpp); the world's keys are left to gimbal-sim.
template <class V, class G>
void visit_gimbal(V& v, G& g) {
  v.section("scenario", [&] {
    visit_loop_rates(v, g.inner_rate_hz, g.estimator_rate_hz, g.latitude_rad);
    v.leave(kWorldScenarioKeys);
  });
  visit_gimbal_sections(v, g.plant, g.estimator, g.fusion, g.controller);
  v.leave(kWorldSections);
  v.leave(kHostSections);
  v.leave(kToolSections);
}

}  // namespace gimbal::config
