#include "gimbal/firmware/config/firmware_config.hpp"

#include <bit>
#include <cmath>

#include "gimbal/estimator/frames.hpp"

namespace gimbal::fw {

namespace {

std::unexpected<ConfigProblem> problem(const char* field, const char* message) {
  return std::unexpected(ConfigProblem{field, message});
}

bool divides(std::uint32_t slow_hz, std::uint32_t fast_hz) {
  return slow_hz > 0 && slow_hz <= fast_hz && fast_hz % slow_hz == 0;
}

}  // namespace

void apply_derived(FirmwareConfig& config) {
  config.controller.rate_hz = static_cast<double>(config.rates.inner_hz);
  config.estimator.rate_hz = static_cast<double>(config.rates.estimator_hz);
  if (config.rates.estimator_hz > 0) {
    config.fusion.step_period_ns = kNsPerS / config.rates.estimator_hz;
  }
  // The DTG driver resets itself only where the loop is already SAFE: its reset (1 ms wait,
  // the register set-up, a self-test of up to 20 ms) blinds the loop for longer than the
  // health monitor's DTG threshold allows, so a reset below it would make fewer bad frames
  // than dtg_fatal_consecutive fatal.
  config.dtg.max_consecutive_faults = config.health.dtg_fatal_consecutive;
  config.guidance.latitude_rad = config.estimator.latitude_rad;
  // Guidance's earth rate (earth-fixed feed-forward, the inertial HOLD reference) follows the
  // estimator's switch, so the two never disagree about the frame the loop holds.
  config.guidance.earth_rate_rad_s =
      config.estimator.earth_rate_enabled ? est::kEarthRate_rad_s : 0.0;
}

std::uint32_t dtg_poll_divider(const FirmwareConfig& config) {
  const std::uint64_t odr_hz = kNsPerS / drivers::dtg::odr_period_ns(config.dtg.odr);
  return odr_hz == 0 ? 1U : static_cast<std::uint32_t>(config.rates.inner_hz / odr_hz);
}

gimbal::Result<void, ConfigProblem> validate(const FirmwareConfig& config,
                                             std::uint64_t min_period_ns) {
  const TaskRates& r = config.rates;
  if (r.inner_hz == 0) {
    return problem("rates.inner_hz", "must be > 0");
  }
  if (kNsPerS % r.inner_hz != 0) {
    return problem("rates.inner_hz", "the inner period must be a whole number of nanoseconds");
  }
  const std::uint64_t period_ns = kNsPerS / r.inner_hz;
  if (period_ns < min_period_ns) {
    return problem("rates.inner_hz", "above what the platform's clock can keep");
  }
  if (!divides(r.estimator_hz, r.inner_hz)) {
    return problem("rates.estimator_hz", "must be > 0 and divide the inner rate");
  }
  if (!divides(r.telemetry_hz, r.inner_hz)) {
    return problem("rates.telemetry_hz", "must be > 0 and divide the inner rate");
  }
  if (!divides(r.health_hz, r.inner_hz)) {
    return problem("rates.health_hz", "must be > 0 and divide the inner rate");
  }
  if (config.rates.estimator_hz > 0 && config.fusion.step_period_ns != kNsPerS / r.estimator_hz) {
    return problem("fusion.step_period_ns", "not the estimator period (call apply_derived)");
  }
  if (config.controller.rate_hz != static_cast<double>(r.inner_hz) ||
      config.estimator.rate_hz != static_cast<double>(r.estimator_hz)) {
    return problem("rates", "controller or estimator rate differs (call apply_derived)");
  }
  if (config.dtg.max_consecutive_faults != config.health.dtg_fatal_consecutive) {
    return problem("dtg.max_consecutive_faults",
                   "must equal health.dtg_fatal_consecutive (call apply_derived)");
  }
  if (!drivers::dtg::DtgDriver::valid_config(config.dtg)) {
    return problem("dtg", "DTG driver settings out of range (docs/drivers/dtg.md)");
  }
  const std::uint64_t odr_period_ns = drivers::dtg::odr_period_ns(config.dtg.odr);
  if (odr_period_ns < period_ns || odr_period_ns % period_ns != 0) {
    return problem("dtg.odr", "the DTG output rate must divide the inner rate");
  }
  if (4ULL * drivers::dtg::filter_bandwidth_hz(config.dtg.filter) * odr_period_ns > kNsPerS) {
    return problem("dtg.filter", "the DTG refuses a filter wider than its output rate / 4");
  }
  for (const drivers::encoder::EncoderConfig& e : config.encoders.encoders) {
    if (!drivers::encoder::validate(e)) {
      return problem("encoders", "encoder settings out of range (docs/drivers/encoder.md)");
    }
  }
  if (!valid(config.tune)) {
    return problem("tune",
                   "a tuning limit is not finite and > 0 (taper: >= 0), or above its ceiling "
                   "(amplitude 2 N m, torque 16 N m, joint rate 1.1 rad/s)");
  }
  // What the parts' own configure() refuse at start(): a saved set that broke one would keep
  // the firmware from starting.
  if (!std::has_single_bit(config.tune.multisine_period_samples)) {
    return problem("tune.multisine_period_samples", "must be a power of two");
  }
  if (!valid(config.health)) {
    return problem("health", "refused by the health monitor (docs/firmware/health.md)");
  }
  if (Guidance guidance; guidance.configure(config.guidance) != GuidanceStatus::kOk) {
    return problem("guidance",
                   "refused by the guidance (gains times its longest step, 0.1 s, at most 1; "
                   "docs/firmware/guidance.md)");
  }
  if (config.can_rx.max_delta_counter < 1 || config.can_rx.max_delta_counter > 14) {
    return problem("can_rx.max_delta_counter", "must be in 1..14");
  }
  if (config.can_rx_budget_per_tick == 0 || config.can_rx_budget_per_tick > 256) {
    return problem("can_rx_budget_per_tick", "must be in 1..256");
  }
  if (!std::isfinite(config.joint_rate_cutoff_hz) || config.joint_rate_cutoff_hz <= 0.0 ||
      config.joint_rate_cutoff_hz >= 0.5 * static_cast<double>(r.inner_hz)) {
    return problem("joint_rate_cutoff_hz", "must be in (0, inner rate / 2)");
  }
  if (!std::isfinite(config.ins_outage_roll_rate_psd_rad2_s) ||
      config.ins_outage_roll_rate_psd_rad2_s < 0.0) {
    return problem("ins_outage_roll_rate_psd_rad2_s", "must be finite and >= 0");
  }
  if (!std::isfinite(config.missed_tick_accel_rad_s2) || config.missed_tick_accel_rad_s2 < 0.0) {
    return problem("missed_tick_accel_rad_s2", "must be finite and >= 0");
  }
  if (!std::isfinite(config.missed_tick_max_error_rad) || config.missed_tick_max_error_rad < 0.0) {
    return problem("missed_tick_max_error_rad", "must be finite and >= 0");
  }
  if (!std::isfinite(config.missed_tick_accel_time_constant_s) ||
      config.missed_tick_accel_time_constant_s <= 0.0 ||
      config.missed_tick_accel_time_constant_s > 60.0) {
    return problem("missed_tick_accel_time_constant_s", "must be in (0, 60] s");
  }
  const double converged = config.warm_start.converged_sigma_rad_s;
  if (!std::isfinite(converged) || converged <= 0.0 || converged > kMaxWarmStartSigma_rad_s) {
    return problem("warm_start.converged_sigma_deg_h", "must be in (0, 100000] deg/h");
  }
  if (!std::isfinite(config.warm_start.save_period_s) || config.warm_start.save_period_s < 1.0 ||
      config.warm_start.save_period_s > 1e7) {
    return problem("warm_start.save_period_s", "must be in [1, 1e7] s");
  }
  if (!std::isfinite(config.temperature.min_span_k) || config.temperature.min_span_k < 1.0 ||
      config.temperature.min_span_k > 100.0) {
    return problem("temperature.min_span_k", "must be in [1, 100] K");
  }
  if (!std::isfinite(config.temperature.observe_period_s) ||
      config.temperature.observe_period_s < 0.1 || config.temperature.observe_period_s > 3600.0) {
    return problem("temperature.observe_period_s", "must be in [0.1, 3600] s");
  }
  if (config.fatal_consecutive_overruns > 1'000'000) {
    return problem("fatal_consecutive_overruns", "must be <= 1000000 (0: never fatal)");
  }
  // Below two periods ordinary jitter would be fatal; above 10 s it never protects anything.
  if (config.fatal_tick_lateness_ns != 0 && (config.fatal_tick_lateness_ns < 2 * period_ns ||
                                             config.fatal_tick_lateness_ns > 10 * kNsPerS)) {
    return problem("fatal_tick_lateness_ns",
                   "must be 0 (never fatal) or between two inner periods and 10 s");
  }
  return {};
}

}  // namespace gimbal::fw
