// The one list of TOML keys of SimConfig (internal). visit_config() walks every key once, with
// its field, its unit (the factor from the TOML unit to the struct's SI unit) and its valid
// range; the loader (config_load.cpp), the writer (config_write.cpp) and the validator
// (config_validate.cpp) are visitors of this walk, so the three cannot disagree about a key.
//
// A visitor V provides, each templated on the field type F (const for the writer and the
// validator, mutable for the loader):
//   section(key, fn)                   nested table; fn() visits its keys
//   number(key, F& double, unit, Range)
//   vector(key, F& Eigen vector, unit, Range)   Range applies to every element
//   matrix3(key, F& Eigen::Matrix3d, unit)
//   boolean(key, F& bool)
//   integer(key, F& integral, lo, hi)
//   integer_array(key, F& std::array<integral, N>, lo, hi)
//   choice(key, F& enum, std::span<const Choice<E>>)
//   preset(key, F& std::string name, G& MotionProfile)   resets the profile when read
//   table_array(key, F& std::vector<T>, element_fn)       element_fn(v, T&) visits an element
// Cross-field rules (rate ratios, inertia, the pitch limit) are in config_validate.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::detail {

/// Valid interval of a number, in the TOML unit. Non-finite values are refused unless
/// allow_inf (NaN always is). [lo, hi] is what the number can mean; [sane_lo, sane_hi] is what
/// a gimbal run can mean: a value outside it (a 1e300 kg gimbal, a 1e-300 deg/s quantization)
/// is refused as well, with that interval in the message (docs/config.md, "Limits").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool allow_inf = false;
  double sane_lo = -std::numeric_limits<double>::infinity();
  double sane_hi = std::numeric_limits<double>::infinity();
};

inline constexpr Range kAny{};
inline constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true, false, false};
inline constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false,
                                    false};
inline constexpr Range kPositiveOrInf{0.0, std::numeric_limits<double>::infinity(), true, false,
                                      true};
[[nodiscard]] constexpr Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }
[[nodiscard]] constexpr Range open(double lo, double hi) { return Range{lo, hi, true, true}; }
/// r, with the finite values a run can mean limited to [sane_lo, sane_hi].
[[nodiscard]] constexpr Range sane(Range r, double sane_lo, double sane_hi) {
  r.sane_lo = sane_lo;
  r.sane_hi = sane_hi;
  return r;
}
/// r, at most sane_hi.
[[nodiscard]] constexpr Range at_most(Range r, double sane_hi) {
  return sane(r, -std::numeric_limits<double>::infinity(), sane_hi);
}

// The limits of docs/config.md, "Limits", in the TOML units.
inline constexpr double kMaxDuration_s = 1e6;       // 11.6 days
inline constexpr double kMaxRate_hz = 1e5;          // 10 us steps
inline constexpr double kMaxAngle_deg = 360.0;      // offsets, initial angles
inline constexpr double kMaxAmplitude_deg = 180.0;  // sinusoid amplitudes
inline constexpr double kMaxOmega_rad_s = 1e4;      // 1.6 kHz
inline constexpr double kMaxPhase_rad = 1e3;
inline constexpr double kMaxJointRate_deg_s = 1e3;
inline constexpr double kMaxAccel_m_s2 = 1e3;  // 100 g
inline constexpr double kMaxVehicleLever_m = 100.0;
inline constexpr double kMaxGimbalLever_m = 10.0;
inline constexpr double kMinMass_kg = 0.01;
inline constexpr double kMaxMass_kg = 1e4;
inline constexpr double kMaxDamping_N_m_s_rad = 1e4;
inline constexpr double kMaxGravity_m_s2 = 100.0;
inline constexpr double kMaxBias_deg_h = 1e5;  // 28 deg/s
inline constexpr double kMaxArw_deg_sqrt_h = 1e3;
inline constexpr double kMaxTau_s = 1e7;  // 116 days
inline constexpr double kMaxQuantization_deg_s = 10.0;
inline constexpr double kMinQuantization_deg_s = 1e-9;  // below, x / q overflows for x ~ 1e300
inline constexpr std::int64_t kMinCountsPerRev = 360;   // 1 deg: coarser is no encoder
inline constexpr double kMinInertia_kg_m2 = 1e-6;       // principal moments
inline constexpr double kMaxInertia_kg_m2 = 1e4;
inline constexpr double kMaxLatency_s = 10.0;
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
inline constexpr Range kOmega = at_most(kNonNegative, kMaxOmega_rad_s);
inline constexpr Range kPhase = sane(kAny, -kMaxPhase_rad, kMaxPhase_rad);

template <class E>
struct Choice {
  std::string_view name;
  E value;
};

inline constexpr std::array<Choice<InsEulerErrorModel>, 2> kEulerErrorModels = {
    Choice<InsEulerErrorModel>{"white", InsEulerErrorModel::kWhite},
    Choice<InsEulerErrorModel>{"gauss_markov", InsEulerErrorModel::kGaussMarkov}};

// Units: TOML value * unit = struct value.
inline constexpr double kOne = 1.0;
inline constexpr double kDeg = est::units::kDeg;
inline constexpr double kDegH = est::units::kDegPerHour;
inline constexpr double kDegSqrtH = est::units::kDegPerSqrtHour;
inline constexpr double kPpm = 1e-6;
inline constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

template <class V, class T>
void visit_sine_term(V& v, T& term) {
  v.number("amplitude_deg", term.amplitude_rad, kDeg,
           sane(kAny, -kMaxAmplitude_deg, kMaxAmplitude_deg));
  v.number("omega_rad_s", term.omega_rad_s, kOne, kOmega);
  v.number("phase_rad", term.phase_rad, kOne, kPhase);
}

template <class V, class T>
void visit_accel_term(V& v, T& term) {
  v.vector("amplitude_m_s2", term.amplitude_m_s2, kOne,
           sane(kAny, -kMaxAccel_m_s2, kMaxAccel_m_s2));
  v.number("omega_rad_s", term.omega_rad_s, kOne, kOmega);
  v.number("phase_rad", term.phase_rad, kOne, kPhase);
}

template <class V, class A>
void visit_angle(V& v, std::string_view key, A& angle) {
  v.section(key, [&] {
    v.number("offset_deg", angle.offset_rad, kDeg, sane(kAny, -kMaxAngle_deg, kMaxAngle_deg));
    v.table_array("terms", angle.terms, [](auto& ev, auto& t) { visit_sine_term(ev, t); });
  });
}

template <class V, class S>
void visit_scenario(V& v, S& s) {
  v.number("duration_s", s.duration_s, kOne, at_most(kPositive, kMaxDuration_s));
  v.integer("seed", s.seed, std::int64_t{0}, kMaxSeed);
  v.number("inner_rate_hz", s.inner_rate_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.integer("plant_substeps", s.plant_substeps, std::int64_t{1}, std::int64_t{1000});
  v.number("estimator_rate_hz", s.estimator_rate_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("latitude_deg", s.latitude_rad, kDeg, closed(-90.0, 90.0));
  v.boolean("earth_rate_enabled", s.earth_rate_enabled);
  v.boolean("bias_estimation", s.bias_estimation);
  v.integer("output_decimation", s.output_decimation, std::int64_t{1},
            std::int64_t{std::numeric_limits<int>::max()});
  v.section("initial", [&] {
    constexpr Range kJointRate = sane(kAny, -kMaxJointRate_deg_s, kMaxJointRate_deg_s);
    v.number("psi_m_deg", s.initial_psi_m_rad, kDeg, sane(kAny, -kMaxAngle_deg, kMaxAngle_deg));
    v.number("theta_m_deg", s.initial_theta_m_rad, kDeg, open(-90.0, 90.0));
    v.number("psi_m_rate_deg_s", s.initial_psi_m_rate_rad_s, kDeg, kJointRate);
    v.number("theta_m_rate_deg_s", s.initial_theta_m_rate_rad_s, kDeg, kJointRate);
  });
  v.section("motion", [&] {
    // First: a preset replaces the whole profile, the keys below then override parts of it.
    v.preset("preset", s.motion_preset, s.motion);
    auto& m = s.motion;
    v.vector("r_t_b_b_m", m.r_t_b_b_m, kOne, sane(kAny, -kMaxVehicleLever_m, kMaxVehicleLever_m));
    v.vector("linear_accel_b_m_s2", m.linear_accel_b_m_s2, kOne,
             sane(kAny, -kMaxAccel_m_s2, kMaxAccel_m_s2));
    v.table_array("linear_accel_terms", m.linear_accel_terms,
                  [](auto& ev, auto& t) { visit_accel_term(ev, t); });
    visit_angle(v, "roll", m.roll);
    visit_angle(v, "pitch", m.pitch);
    visit_angle(v, "yaw", m.yaw);
    visit_angle(v, "psi_t", m.psi_t);
    v.section("structural", [&] {
      v.table_array("terms", m.structural, [](auto& ev, auto& t) { visit_sine_term(ev, t); });
    });
  });
}

template <class V, class D>
void visit_dtg(V& v, D& d) {
  v.vector("fixed_bias_deg_h", d.fixed_bias_rad_s, kDegH, kBias);
  v.boolean("draw_fixed_bias", d.draw_fixed_bias);
  v.number("fixed_bias_sigma_deg_h", d.fixed_bias_sigma_rad_s, kDegH, kBiasSigma);
  v.number("bias_instability_deg_h", d.bias_instability_rad_s, kDegH, kBiasSigma);
  v.number("bias_instability_tau_s", d.bias_instability_tau_s, kOne, kTau);
  v.number("arw_deg_sqrt_h", d.arw_rad_sqrt_s, kDegSqrtH, kArw);
  v.vector("scale_factor_error_ppm", d.scale_factor_error, kPpm, open(-1e6, 1e6));
  // And 0 (off) or at least kMinQuantization_deg_s (config_validate.cpp).
  v.number("quantization_deg_s", d.quantization_rad_s, kDeg,
           at_most(kNonNegative, kMaxQuantization_deg_s));
}

template <class V, class I>
void visit_ins(V& v, I& i) {
  v.number("rate_hz", i.rate_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("latency_s", i.latency_s, kOne, at_most(kNonNegative, kMaxLatency_s));
  v.vector("euler_sigma_deg", i.euler_sigma_rad, kDeg, at_most(kNonNegative, kMaxEulerSigma_deg));
  v.choice("euler_error_model", i.euler_error_model,
           std::span<const Choice<InsEulerErrorModel>>(kEulerErrorModels));
  v.number("euler_tau_s", i.euler_tau_s, kOne, kTau);
  v.vector("rate_fixed_bias_deg_h", i.rate_fixed_bias_rad_s, kDegH, kBias);
  v.boolean("draw_rate_fixed_bias", i.draw_rate_fixed_bias);
  v.number("rate_fixed_bias_sigma_deg_h", i.rate_fixed_bias_sigma_rad_s, kDegH, kBiasSigma);
  v.number("rate_bias_instability_deg_h", i.rate_bias_instability_rad_s, kDegH, kBiasSigma);
  v.number("rate_bias_instability_tau_s", i.rate_bias_instability_tau_s, kOne, kTau);
  v.number("rate_arw_deg_sqrt_h", i.rate_arw_rad_sqrt_s, kDegSqrtH, kArw);
}

template <class V, class P>
void visit_plant(V& v, P& p) {
  constexpr Range kMass = sane(kPositive, kMinMass_kg, kMaxMass_kg);
  constexpr Range kLever = sane(kAny, -kMaxGimbalLever_m, kMaxGimbalLever_m);
  constexpr Range kDamping = at_most(kNonNegative, kMaxDamping_N_m_s_rad);
  v.number("m_a_kg", p.m_a_kg, kOne, kMass);
  v.number("m_m_kg", p.m_m_kg, kOne, kMass);
  // Principal moments in [kMinInertia_kg_m2, kMaxInertia_kg_m2] (config_validate.cpp).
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

template <class V, class E>
void visit_estimator(V& v, E& e) {
  v.boolean("earth_rate_enabled", e.earth_rate_enabled);
  v.vector("arw_deg_sqrt_h", e.arw_rad_sqrt_s, kDegSqrtH, kArw);
  v.vector("bias_instability_deg_h", e.bias_instability_rad_s, kDegH, kBiasSigma);
  v.vector("bias_instability_tau_s", e.bias_instability_tau_s, kOne, kTau);
  v.vector("bias_state_tau_s", e.bias_state_tau_s, kOne, kPositiveOrInf);
  v.vector("bias_prior_deg_h", e.bias_prior_rad_s, kDegH, at_most(kPositive, kMaxBiasPrior_deg_h));
  v.vector("attitude_prior_deg", e.attitude_prior_rad, kDeg,
           at_most(kPositive, kMaxAttitudePrior_deg));
  v.vector("ins_euler_sigma_deg", e.ins_euler_sigma_rad, kDeg,
           at_most(kPositive, kMaxEulerSigma_deg));
  v.vector("encoder_sigma_deg", e.encoder_sigma_rad, kDeg,
           at_most(kPositive, kMaxEncoderSigma_deg));
  v.boolean("model_roll_coupling", e.model_roll_coupling);
  v.number("innovation_gate_nis", e.innovation_gate_nis, kOne, at_most(kNonNegative, kMaxNisGate));
}

template <class V, class C>
void visit_controller(V& v, C& c) {
  v.number("wn_hz", c.wn_hz, kOne, kPositive);
  v.number("xi", c.xi, kOne, at_most(kPositive, kMaxDampingRatio));
  v.number("tau_max_a_N_m", c.tau_max_a_N_m, kOne, at_most(kPositive, kMaxTorque_N_m));
  v.number("tau_max_e_N_m", c.tau_max_e_N_m, kOne, at_most(kPositive, kMaxTorque_N_m));
  v.number("max_elevation_deg", c.max_elevation_rad, kDeg, open(0.0, 90.0));
  v.boolean("anti_windup", c.anti_windup);
}

/// Every key of the document, in the order the writer emits them.
template <class V, class Cfg>
void visit_config(V& v, Cfg& c) {
  v.section("scenario", [&] { visit_scenario(v, c.scenario); });
  v.section("sensors", [&] {
    v.section("dtg", [&] { visit_dtg(v, c.sensors.dtg); });
    v.section("ins", [&] { visit_ins(v, c.sensors.ins); });
    v.section("encoders", [&] {
      v.vector("sigma_deg", c.sensors.encoders.sigma_rad, kDeg,
               at_most(kNonNegative, kMaxEncoderSigma_deg));
      // And 0 (off) or at least kMinCountsPerRev (config_validate.cpp).
      v.integer_array("counts_per_rev", c.sensors.encoders.counts_per_rev, std::int64_t{0},
                      std::int64_t{std::numeric_limits<std::uint32_t>::max()});
    });
  });
  v.section("plant", [&] { visit_plant(v, c.plant); });
  v.section("estimator", [&] { visit_estimator(v, c.estimator); });
  v.section("fusion", [&] {
    v.boolean("latency_compensation", c.fusion.latency_compensation);
    v.integer("history_steps", c.fusion.history_steps, std::int64_t{1},
              std::int64_t{kMaxFusionHistorySteps});
  });
  v.section("controller", [&] { visit_controller(v, c.controller); });
  v.section("verdict", [&] {
    v.number("max_rejected_fraction", c.verdict.max_rejected_fraction, kOne, closed(0.0, 1.0));
    v.number("max_attitude_error_deg", c.verdict.max_attitude_error_rad, kDeg,
             Range{0.0, 180.0, true, false, false});
    v.boolean("fail_on_gimbal_lock", c.verdict.fail_on_gimbal_lock);
  });
}

}  // namespace gimbal::sim::detail
