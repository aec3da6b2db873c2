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
//   leave(keys)                        keys another reader owns (the reader marks them read)
// The gimbal's own keys ([scenario]'s rates, [plant], [estimator], [fusion], [controller]) are
// gimbal/firmware/params/gimbal_schema.hpp's, which the board's gimbal-fw reads them with.
// Cross-field rules (rate ratios, inertia, the pitch limit) are in config_validate.cpp and
// config::check_gimbal_rules().
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "gimbal/config/range.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/firmware/params/gimbal_schema.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::detail {

using config::at_most;
using config::Choice;
using config::closed;
using config::kAny;
using config::kArw;
using config::kBias;
using config::kBiasSigma;
using config::kDeg;
using config::kDegH;
using config::kDegSqrtH;
using config::kMaxEncoderSigma_deg;
using config::kMaxEulerSigma_deg;
using config::kMaxRate_hz;
using config::kNonNegative;
using config::kOne;
using config::kPositive;
using config::kTau;
using config::open;
using config::Range;
using config::sane;

// The limits of docs/config.md, "Limits", in the TOML units.
inline constexpr double kMaxDuration_s = 1e6;       // 11.6 days
inline constexpr double kMaxAngle_deg = 360.0;      // offsets, initial angles
inline constexpr double kMaxAmplitude_deg = 180.0;  // sinusoid amplitudes
inline constexpr double kMaxOmega_rad_s = 1e4;      // 1.6 kHz
inline constexpr double kMaxPhase_rad = 1e3;
inline constexpr double kMaxJointRate_deg_s = 1e3;
inline constexpr double kMaxAccel_m_s2 = 1e3;  // 100 g
inline constexpr double kMaxVehicleLever_m = 100.0;
inline constexpr double kMaxQuantization_deg_s = 10.0;
inline constexpr double kMinQuantization_deg_s = 1e-9;  // below, x / q overflows for x ~ 1e300
inline constexpr std::int64_t kMinCountsPerRev = 360;   // 1 deg: coarser is no encoder
inline constexpr double kMaxLatency_s = 10.0;
inline constexpr double kMaxStiffness = 1e8;  // N m/rad: a 10-kHz mode on a 0.02 kg m^2 rotor
inline constexpr double kMaxMisalignment_deg = 10.0;  // a mount, not a second vehicle
inline constexpr double kMaxHiddenDelay_s = 1.0;
inline constexpr double kMaxDelayJitter_s = 0.1;

inline constexpr Range kOmega = at_most(kNonNegative, kMaxOmega_rad_s);
inline constexpr Range kPhase = sane(kAny, -kMaxPhase_rad, kMaxPhase_rad);

inline constexpr std::array<Choice<InsEulerErrorModel>, 2> kEulerErrorModels = {
    Choice<InsEulerErrorModel>{"white", InsEulerErrorModel::kWhite},
    Choice<InsEulerErrorModel>{"gauss_markov", InsEulerErrorModel::kGaussMarkov}};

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
  config::visit_loop_rates(v, s.inner_rate_hz, s.estimator_rate_hz, s.latitude_rad);
  v.integer("plant_substeps", s.plant_substeps, std::int64_t{1}, std::int64_t{1000});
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
  // The temperature warm-up and the bias's temperature coefficient (docs/config.md).
  constexpr Range kTemperature = closed(-40.0, 85.0);  // the DTG's rated range
  v.vector("bias_temperature_deg_h_per_k", d.bias_temperature_rad_s_per_k, kDegH, kBias);
  v.number("bias_reference_temperature_c", d.bias_reference_temperature_c, kOne, kTemperature);
  v.number("temperature_start_c", d.temperature_start_c, kOne, kTemperature);
  v.number("temperature_end_c", d.temperature_end_c, kOne, kTemperature);
  v.number("warmup_tau_s", d.warmup_tau_s, kOne, kTau);
}

template <class V, class I>
void visit_ins(V& v, I& i) {
  v.number("rate_hz", i.rate_hz, kOne, at_most(kPositive, kMaxRate_hz));
  v.number("latency_s", i.latency_s, kOne, at_most(kNonNegative, kMaxLatency_s));
  v.vector("euler_sigma_deg", i.euler_sigma_rad, kDeg, at_most(kNonNegative, kMaxEulerSigma_deg));
  v.choice("euler_error_model", i.euler_error_model,
           std::span<const Choice<InsEulerErrorModel>>(kEulerErrorModels));
  v.number("euler_tau_s", i.euler_tau_s, kOne, kTau);
  v.vector("euler_tau_axis_s", i.euler_tau_axis_s, kOne, at_most(kNonNegative, config::kMaxTau_s));
  v.number("heading_random_walk_deg_sqrt_h", i.heading_random_walk_rad_sqrt_s, kDegSqrtH, kArw);
  v.number("schuler_amplitude_deg", i.schuler_amplitude_rad, kDeg,
           at_most(kNonNegative, kMaxEulerSigma_deg));
  v.number("schuler_phase_deg", i.schuler_phase_rad, kDeg,
           sane(kAny, -kMaxAngle_deg, kMaxAngle_deg));
  v.vector("mount_misalignment_deg", i.mount_misalignment_rad, kDeg,
           sane(kAny, -kMaxMisalignment_deg, kMaxMisalignment_deg));
  v.number("undisclosed_delay_s", i.undisclosed_delay_s, kOne,
           at_most(kNonNegative, kMaxHiddenDelay_s));
  v.number("delay_jitter_s", i.delay_jitter_s, kOne, at_most(kNonNegative, kMaxDelayJitter_s));
  v.vector("rate_fixed_bias_deg_h", i.rate_fixed_bias_rad_s, kDegH, kBias);
  v.boolean("draw_rate_fixed_bias", i.draw_rate_fixed_bias);
  v.number("rate_fixed_bias_sigma_deg_h", i.rate_fixed_bias_sigma_rad_s, kDegH, kBiasSigma);
  v.number("rate_bias_instability_deg_h", i.rate_bias_instability_rad_s, kDegH, kBiasSigma);
  v.number("rate_bias_instability_tau_s", i.rate_bias_instability_tau_s, kOne, kTau);
  v.number("rate_arw_deg_sqrt_h", i.rate_arw_rad_sqrt_s, kDegSqrtH, kArw);
}

template <class V, class M>
void visit_torsional_mode(V& v, M& m) {
  // A stiff shaft needs a rotor: rotor_inertia_kg_m2 > 0 when stiffness_N_m_rad > 0
  // (config_validate.cpp).
  v.number("rotor_inertia_kg_m2", m.rotor_inertia_kg_m2, kOne,
           at_most(kNonNegative, config::kMaxInertia_kg_m2));
  v.number("stiffness_N_m_rad", m.stiffness_N_m_rad, kOne, at_most(kNonNegative, kMaxStiffness));
  v.number("damping_N_m_s_rad", m.damping_N_m_s_rad, kOne,
           at_most(kNonNegative, config::kMaxDamping_N_m_s_rad));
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
  config::visit_gimbal_sections(v, c.plant, c.estimator, c.fusion, c.controller);
  v.section("verdict", [&] {
    v.number("max_rejected_fraction", c.verdict.max_rejected_fraction, kOne, closed(0.0, 1.0));
    v.number("max_attitude_error_deg", c.verdict.max_attitude_error_rad, kDeg,
             Range{0.0, 180.0, true, false, false});
    v.boolean("fail_on_gimbal_lock", c.verdict.fail_on_gimbal_lock);
  });
  v.section("truth", [&] {
    v.boolean("own_plant", c.truth.own_plant);
    v.section("plant", [&] { config::visit_plant(v, c.truth.plant); });
    v.number("inertia_scale", c.truth.inertia_scale, kOne, sane(kPositive, 0.1, 10.0));
    v.number("friction_add_a_N_m_s_rad", c.truth.friction_add_a_N_m_s_rad, kOne,
             at_most(kNonNegative, config::kMaxDamping_N_m_s_rad));
    v.number("friction_add_e_N_m_s_rad", c.truth.friction_add_e_N_m_s_rad, kOne,
             at_most(kNonNegative, config::kMaxDamping_N_m_s_rad));
    v.section("drive_azimuth", [&] { visit_torsional_mode(v, c.truth.drive.azimuth); });
    v.section("drive_elevation", [&] { visit_torsional_mode(v, c.truth.drive.elevation); });
  });
}

}  // namespace gimbal::sim::detail
