// The TOML keys of [firmware]: the firmware's own settings beyond the gimbal's sections (task
// rates, the overrun policy, the CAN budget, [firmware.health], [firmware.guidance],
// [firmware.tune], [firmware.warm_start], [firmware.temperature]). As gimbal_schema.hpp does for
// the gimbal's sections, visit_firmware() walks each key once, with its field in a
// fw::FirmwareConfig, its unit (TOML value * unit = struct value) and its range; gimbal-fw's
// reader, writer and range check (tools/fw_config) and the parameter table (param_table.hpp)
// are its visitors, so none can disagree about a key.
//
// When a change takes effect (docs/firmware/parameters.md, "When a set takes effect"):
//   v.live(fn)        at the next task boundary, in any mode;
//   v.at_restart(fn)  at the next start: a set is accepted in any mode and saved, and the
//                     running firmware keeps what it started with (the scheduler's grid and
//                     policy, the health monitor's thresholds, the guidance, the receiver);
//   neither           at the next task boundary, only in CAGE or SAFE.
// v.integer_number(key, field, unit, range): an integer count (ns, us) that the file gives as
// a number in a coarser unit (ms).
// Portable: templates over the visitor and the config, no strings, no heap.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/firmware/params/config_range.hpp"
#include "gimbal/firmware/params/gimbal_schema.hpp"

namespace gimbal::config {

inline constexpr std::array<Choice<fw::OverrunPolicy>, 2> kOverrunPolicies = {
    Choice<fw::OverrunPolicy>{"skip", fw::OverrunPolicy::kSkip},
    Choice<fw::OverrunPolicy>{"catch_up", fw::OverrunPolicy::kCatchUp}};

// Units: TOML value * unit = struct value.
inline constexpr double kMsInNs = 1e6;
inline constexpr double kMsInUs = 1e3;

template <class V, class H>
void visit_firmware_health(V& v, H& h) {
  v.integer_number("ins_timeout_ms", h.ins_timeout_ns, kMsInNs, closed(1.0, 10'000.0));
  v.integer("dtg_fatal_consecutive", h.dtg_fatal_consecutive, 1, 100'000);
  v.integer("encoder_fatal_consecutive", h.encoder_fatal_consecutive, 1, 100'000);
  v.number("encoder_fatal_uncertainty_deg", h.encoder_fatal_uncertainty_rad, kDeg,
           closed(1e-6, 180.0));
  v.number("divergence_nis", h.divergence_nis, kOne, closed(1.0, 1e6));
  v.integer("divergence_consecutive", h.divergence_consecutive, 1, 100'000);
  v.number("max_attitude_sigma_deg", h.max_attitude_sigma_rad, kDeg, closed(1e-6, 180.0));
}

template <class V, class G>
void visit_firmware_guidance(V& v, G& g) {
  v.number("slew_max_rate_deg_s", g.slew_max_rate_rad_s, kDeg, closed(1e-3, 360.0));
  v.number("slew_max_accel_deg_s2", g.slew_max_accel_rad_s2, kDeg, closed(1e-3, 36000.0));
  v.number("cage_gain_1_s", g.cage_gain_1_s, kOne, closed(1e-3, 100.0));
  v.number("cage_max_rate_deg_s", g.cage_max_rate_rad_s, kDeg, closed(1e-3, 360.0));
  v.number("hold_gain_1_s", g.hold_gain_1_s, kOne, closed(1e-4, 10.0));
  v.number("hold_max_rate_deg_s", g.hold_max_rate_rad_s, kDeg, closed(1e-4, 10.0));
}

template <class V, class T>
void visit_firmware_tune(V& v, T& t) {
  // The ceilings are what the GMB_TuneSample frames carry (fw::kTune*Ceiling*).
  v.number("max_amplitude_N_m", t.max_amplitude_N_m, kOne,
           closed(1e-3, fw::kTuneAmplitudeCeiling_N_m));
  v.number("max_duration_s", t.max_duration_s, kOne, closed(0.1, 1023.0));
  v.number("max_torque_N_m", t.max_torque_N_m, kOne, closed(1e-2, fw::kTuneTorqueCeiling_N_m));
  v.number("max_joint_rate_deg_s", t.max_joint_rate_rad_s, kDeg,
           closed(1e-2, fw::kTuneJointRateCeiling_rad_s / kDeg));
  v.number("max_excursion_deg", t.max_excursion_rad, kDeg, closed(1e-2, 90.0));
  v.number("taper_s", t.taper_s, kOne, closed(0.0, 60.0));
  v.integer("multisine_period_samples", t.multisine_period_samples, 64, 65536);
}

/// Every key of [firmware] and its sub-tables, in the order the writer emits them.
template <class V, class F>
void visit_firmware(V& v, F& f) {
  v.section("firmware", [&] {
    v.at_restart([&] {
      v.integer("telemetry_hz", f.rates.telemetry_hz, 1, 10000);
      v.integer("health_hz", f.rates.health_hz, 1, 10000);
      v.choice("overrun_policy", f.overrun_policy,
               std::span<const Choice<fw::OverrunPolicy>>(kOverrunPolicies));
      v.integer("fatal_consecutive_overruns", f.fatal_consecutive_overruns, 0, 1'000'000);
      v.integer_number("fatal_tick_lateness_ms", f.fatal_tick_lateness_ns, kMsInNs,
                       closed(0.0, 10'000.0));
    });
    v.live([&] {
      v.integer("can_rx_budget_per_tick", f.can_rx_budget_per_tick, 1, 256);
      v.boolean("publish_estimator_inputs", f.publish_estimator_inputs);
    });
    // The INS receiver's latency budget, and the thresholds the health monitor latches
    // faults on: a change must not clear what the running firmware has seen.
    v.at_restart([&] {
      v.integer_number("ins_max_age_ms", f.can_rx.max_age_us, kMsInUs, closed(1.0, 1000.0));
      v.section("health", [&] { visit_firmware_health(v, f.health); });
      // Guidance::configure() forgets the hold reference: never under a running loop.
      v.section("guidance", [&] { visit_firmware_guidance(v, f.guidance); });
    });
    // A tuning run's limits: at a boundary in CAGE or SAFE (no run is going on).
    v.section("tune", [&] { visit_firmware_tune(v, f.tune); });
    v.section("warm_start", [&] {
      v.live([&] {
        v.number("converged_sigma_deg_h", f.warm_start.converged_sigma_rad_s, kDegH,
                 closed(0.01, fw::kMaxWarmStartSigma_rad_s / kDegH));
        v.number("save_period_s", f.warm_start.save_period_s, kOne, closed(1.0, 1e7));
      });
    });
    v.section("temperature", [&] {
      // The model is fitted at start (with min_span_k) and fed forward all run.
      v.at_restart([&] {
        v.boolean("compensate", f.temperature.compensate);
        v.number("min_span_k", f.temperature.min_span_k, kOne, closed(1.0, 100.0));
      });
      v.live([&] {
        v.number("observe_period_s", f.temperature.observe_period_s, kOne, closed(0.1, 3600.0));
      });
    });
  });
}

}  // namespace gimbal::config
