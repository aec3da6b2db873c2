#include "gimbal/fw_config/host_config.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <numbers>
#include <optional>
#include <span>

#include "gimbal/config/toml_reader.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/fw_config/firmware_check.hpp"

namespace gimbal::hostcfg {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using config::closed;
using config::TomlReader;

constexpr std::array<config::Choice<fw::OverrunPolicy>, 2> kOverrunPolicies = {
    config::Choice<fw::OverrunPolicy>{"skip", fw::OverrunPolicy::kSkip},
    config::Choice<fw::OverrunPolicy>{"catch_up", fw::OverrunPolicy::kCatchUp}};

void read_firmware(TomlReader& r, FirmwareSettings& f) {
  r.integer("telemetry_hz", f.telemetry_hz, 1, 10000);
  r.integer("health_hz", f.health_hz, 1, 10000);
  r.choice("overrun_policy", f.overrun_policy,
           std::span<const config::Choice<fw::OverrunPolicy>>(kOverrunPolicies));
  r.integer("fatal_consecutive_overruns", f.fatal_consecutive_overruns, 0, 1'000'000);
  r.number_in("fatal_tick_lateness_ms", f.fatal_tick_lateness_ms, 1.0, closed(0.0, 10'000.0));
  r.integer("can_rx_budget_per_tick", f.can_rx_budget_per_tick, 1, 256);
  r.boolean("publish_estimator_inputs", f.publish_estimator_inputs);
  r.number_in("ins_max_age_ms", f.ins_max_age_ms, 1.0, closed(1.0, 1000.0));
  r.section("health", [&] {
    fw::HealthConfig& h = f.health;
    double ins_timeout_ms = static_cast<double>(h.ins_timeout_ns) * 1e-6;
    r.number_in("ins_timeout_ms", ins_timeout_ms, 1.0, closed(1.0, 10'000.0));
    h.ins_timeout_ns = static_cast<std::uint64_t>(std::llround(ins_timeout_ms * 1e6));
    r.integer("dtg_fatal_consecutive", h.dtg_fatal_consecutive, 1, 100'000);
    r.integer("encoder_fatal_consecutive", h.encoder_fatal_consecutive, 1, 100'000);
    r.number_in("encoder_fatal_uncertainty_deg", h.encoder_fatal_uncertainty_rad, kDeg,
                closed(1e-6, 180.0));
    r.number_in("divergence_nis", h.divergence_nis, 1.0, closed(1.0, 1e6));
    r.integer("divergence_consecutive", h.divergence_consecutive, 1, 100'000);
    r.number_in("max_attitude_sigma_deg", h.max_attitude_sigma_rad, kDeg, closed(1e-6, 180.0));
  });
  r.section("guidance", [&] {
    fw::GuidanceConfig& g = f.guidance;
    r.number_in("slew_max_rate_deg_s", g.slew_max_rate_rad_s, kDeg, closed(1e-3, 360.0));
    r.number_in("slew_max_accel_deg_s2", g.slew_max_accel_rad_s2, kDeg, closed(1e-3, 36000.0));
    r.number_in("cage_gain_1_s", g.cage_gain_1_s, 1.0, closed(1e-3, 100.0));
    r.number_in("cage_max_rate_deg_s", g.cage_max_rate_rad_s, kDeg, closed(1e-3, 360.0));
    r.number_in("hold_gain_1_s", g.hold_gain_1_s, 1.0, closed(1e-4, 10.0));
    r.number_in("hold_max_rate_deg_s", g.hold_max_rate_rad_s, kDeg, closed(1e-4, 10.0));
  });
  r.section("tune", [&] {
    fw::TuneLimits& t = f.tune;
    // The ceilings are what the GMB_TuneSample frames carry (fw::kTune*Ceiling*).
    r.number_in("max_amplitude_N_m", t.max_amplitude_N_m, 1.0,
                closed(1e-3, fw::kTuneAmplitudeCeiling_N_m));
    r.number_in("max_duration_s", t.max_duration_s, 1.0, closed(0.1, 1023.0));
    r.number_in("max_torque_N_m", t.max_torque_N_m, 1.0, closed(1e-2, fw::kTuneTorqueCeiling_N_m));
    r.number_in("max_joint_rate_deg_s", t.max_joint_rate_rad_s, kDeg,
                closed(1e-2, fw::kTuneJointRateCeiling_rad_s / kDeg));
    r.number_in("max_excursion_deg", t.max_excursion_rad, kDeg, closed(1e-2, 90.0));
    r.number_in("taper_s", t.taper_s, 1.0, closed(0.0, 60.0));
    r.integer("multisine_period_samples", t.multisine_period_samples, 64, 65536);
  });
  r.section("warm_start", [&] {
    fw::WarmStartPolicy& w = f.warm_start;
    r.number_in("converged_sigma_deg_h", w.converged_sigma_rad_s, est::units::kDegPerHour,
                closed(0.01, fw::kMaxWarmStartSigma_rad_s / est::units::kDegPerHour));
    r.number_in("save_period_s", w.save_period_s, 1.0, closed(1.0, 1e7));
  });
  r.section("temperature", [&] {
    fw::TemperaturePolicy& t = f.temperature;
    r.boolean("compensate", t.compensate);
    r.number_in("min_span_k", t.min_span_k, 1.0, closed(1.0, 100.0));
    r.number_in("observe_period_s", t.observe_period_s, 1.0, closed(0.1, 3600.0));
  });
}

void read_realtime(TomlReader& s, platform::linux_os::RealtimeConfig& r) {
  s.integer("priority", r.fifo_priority, 0, 99);
  s.boolean("lock_memory", r.lock_memory);
  std::size_t kib = r.prefault_stack_bytes / 1024;
  s.integer("prefault_stack_kib", kib, 0, 65536);
  r.prefault_stack_bytes = kib * 1024;
  s.integer_list("cpus", r.cpus, 0, 1024, 0, 4095);
}

void read_board(TomlReader& s, BoardConfig& b) {
  s.string("can_interface", b.can_interface);
  s.string("spi_device", b.spi_device);
  s.integer("spi_clock_hz", b.spi_clock_hz, 1'000'000, 8'000'000);
  std::string chip = b.encoder_lines.empty() ? "gpiochip0" : b.encoder_lines.front().chip;
  s.string("encoder_chip", chip);
  std::vector<unsigned> offsets;
  for (const auto& l : b.encoder_lines) {
    offsets.push_back(l.offset);
  }
  s.integer_list("encoder_offsets", offsets, 9, 9, 0, 1023);
  b.encoder_lines.clear();
  for (unsigned o : offsets) {
    b.encoder_lines.push_back({chip, o});
  }
  s.integer("encoder_lines_per_rev", b.encoder_lines_per_rev, 1, 1 << 29);
  s.boolean("encoder_has_index", b.encoder_has_index);
  s.integer_array("encoder_direction", b.encoder_direction, -1, 1);
  s.numbers_in("encoder_offset_deg", b.encoder_offset_rad, kDeg, closed(-360.0, 360.0));
  s.string("pwm_sysfs_root", b.pwm.sysfs_root);
  s.integer("pwm_az_chip", b.pwm.azimuth.chip, 0, 1023);
  s.integer("pwm_az_channel", b.pwm.azimuth.channel, 0, 1023);
  s.integer("pwm_el_chip", b.pwm.elevation.chip, 0, 1023);
  s.integer("pwm_el_channel", b.pwm.elevation.channel, 0, 1023);
  std::uint64_t period = b.pwm.azimuth.period_ns;
  s.integer("pwm_period_ns", period, 1000, 100'000'000);
  b.pwm.azimuth.period_ns = b.pwm.elevation.period_ns = period;
  s.number_in("pwm_az_full_scale_N_m", b.pwm.azimuth.full_scale_N_m, 1.0, closed(1e-3, 1e3));
  s.number_in("pwm_el_full_scale_N_m", b.pwm.elevation.full_scale_N_m, 1.0, closed(1e-3, 1e3));
  s.boolean("pwm_az_inverted", b.pwm.azimuth.inverted);
  s.boolean("pwm_el_inverted", b.pwm.elevation.inverted);
}

}  // namespace

HostConfig default_host_config() {
  HostConfig c;
  c.gimbal = config::default_gimbal_config();
  for (unsigned o = 0; o < 9; ++o) {
    c.board.encoder_lines.push_back({"gpiochip0", o});
  }
  c.board.pwm.azimuth = {.chip = 0,
                         .channel = 0,
                         .period_ns = 50'000,
                         .full_scale_N_m = c.gimbal.controller.tau_max_a_N_m,
                         .inverted = false};
  c.board.pwm.elevation = {.chip = 0,
                           .channel = 1,
                           .period_ns = 50'000,
                           .full_scale_N_m = c.gimbal.controller.tau_max_e_N_m,
                           .inverted = false};
  return c;
}

std::expected<HostConfig, std::string> load_host_config_string(std::string_view toml_text,
                                                               std::string_view source_name) {
  return load_host_config_string(toml_text, source_name, default_host_config());
}

std::expected<HostConfig, std::string> load_host_config_string(std::string_view toml_text,
                                                               std::string_view source_name,
                                                               const HostConfig& base) {
  auto root = config::parse_document(toml_text, source_name);
  if (!root) {
    return std::unexpected(root.error());
  }
  HostConfig c = base;
  TomlReader r(*root);
  config::read_gimbal(r, c.gimbal);
  r.section("firmware", [&] { read_firmware(r, c.firmware); });
  r.section("realtime", [&] { read_realtime(r, c.realtime); });
  r.section("board", [&] { read_board(r, c.board); });
  r.finish();
  if (!r.ok()) {
    return std::unexpected(r.report());
  }
  config::apply_derived(c.gimbal);
  if (auto ok = config::validate_gimbal_config(c.gimbal); !ok) {
    return std::unexpected(ok.error());
  }
  const std::string src(source_name);
  if (auto ok = platform::linux_os::check_realtime_config(c.realtime); !ok) {
    return std::unexpected(fmt::format("{}: realtime: {}", src, ok.error().message));
  }
  if (auto ok = check_firmware(c, src); !ok) {
    return std::unexpected(ok.error());
  }
  return c;
}

std::expected<HostConfig, std::string> load_host_config_file(const std::filesystem::path& path) {
  auto text = config::read_config_text(path);
  if (!text) {
    return std::unexpected(text.error());
  }
  return load_host_config_string(*text, path.string());
}

std::expected<HostConfig, std::string> load_host_config_files(std::span<const std::string> paths) {
  HostConfig c = default_host_config();
  for (const std::string& path : paths) {
    auto text = config::read_config_text(path);
    if (!text) {
      return std::unexpected(text.error());
    }
    auto next = load_host_config_string(*text, path, c);
    if (!next) {
      return std::unexpected(next.error());
    }
    c = std::move(*next);
  }
  return c;
}

void apply_firmware_settings(const FirmwareSettings& s, fw::FirmwareConfig& f) {
  f.rates.telemetry_hz = s.telemetry_hz;
  f.rates.health_hz = s.health_hz;
  f.overrun_policy = s.overrun_policy;
  f.fatal_consecutive_overruns = s.fatal_consecutive_overruns;
  f.fatal_tick_lateness_ns =
      static_cast<std::uint64_t>(std::llround(s.fatal_tick_lateness_ms * 1e6));
  f.can_rx_budget_per_tick = s.can_rx_budget_per_tick;
  f.publish_estimator_inputs = s.publish_estimator_inputs;
  f.can_rx.max_age_us = static_cast<std::uint32_t>(std::llround(s.ins_max_age_ms * 1e3));
  f.health = s.health;
  const double latitude = f.guidance.latitude_rad;
  f.guidance = s.guidance;
  f.guidance.latitude_rad = latitude;
  f.tune = s.tune;
  f.warm_start = s.warm_start;
  f.temperature = s.temperature;
  fw::apply_derived(f);
}

fw::FirmwareConfig firmware_config_for_board(const HostConfig& c) {
  fw::FirmwareConfig f;
  const config::GimbalConfig& sc = c.gimbal;
  f.rates.inner_hz = static_cast<std::uint32_t>(std::llround(sc.inner_rate_hz));
  f.rates.estimator_hz = static_cast<std::uint32_t>(std::llround(sc.estimator_rate_hz));
  f.model = sc.plant;
  f.controller = sc.controller;
  f.estimator = sc.estimator;
  f.fusion.latency_compensation = sc.fusion.latency_compensation;
  f.fusion.history_steps = sc.fusion.history_steps;
  f.dtg.spi_clock_hz = c.board.spi_clock_hz;
  // The highest DTG rate the inner loop reads every sample of (validate() refuses a rate no
  // DTG rate fits), with the widest filter the DTG accepts at it (bandwidth <= ODR / 4,
  // docs/protocols/dtg-spi.md): the driver's default 500 Hz is too wide below 2 kHz.
  if (f.rates.inner_hz > 0 && drivers::dtg::highest_odr_for_inner_period_ns(
                                  est::units::kNsPerS / f.rates.inner_hz, f.dtg.odr)) {
    f.dtg.filter = drivers::dtg::widest_filter_for(f.dtg.odr);
  }
  for (std::size_t i = 0; i < drivers::encoder::kEncoderCount; ++i) {
    drivers::encoder::EncoderConfig& e = f.encoders.encoders[i];
    e.line_a = static_cast<std::uint8_t>(3 * i);
    e.line_b = static_cast<std::uint8_t>(3 * i + 1);
    e.line_index = static_cast<std::uint8_t>(3 * i + 2);
    e.has_index = c.board.encoder_has_index;
    e.lines_per_rev = c.board.encoder_lines_per_rev;
    e.direction = static_cast<std::int8_t>(c.board.encoder_direction[i]);
    e.offset_rad = c.board.encoder_offset_rad[i];
  }
  apply_firmware_settings(c.firmware, f);
  return f;
}

std::string host_sections_to_toml(const HostConfig& c) {
  const FirmwareSettings& f = c.firmware;
  std::string s;
  s += "[firmware]\n";
  s += fmt::format("telemetry_hz = {}\nhealth_hz = {}\n", f.telemetry_hz, f.health_hz);
  s += fmt::format("overrun_policy = \"{}\"\n",
                   f.overrun_policy == fw::OverrunPolicy::kSkip ? "skip" : "catch_up");
  s += fmt::format("fatal_consecutive_overruns = {}\ncan_rx_budget_per_tick = {}\n",
                   f.fatal_consecutive_overruns, f.can_rx_budget_per_tick);
  s += fmt::format("fatal_tick_lateness_ms = {}\n", f.fatal_tick_lateness_ms);
  s += fmt::format("publish_estimator_inputs = {}\n", f.publish_estimator_inputs);
  s += fmt::format("ins_max_age_ms = {}\n", f.ins_max_age_ms);
  s += "\n[firmware.health]\n";
  s += fmt::format("ins_timeout_ms = {}\n", static_cast<double>(f.health.ins_timeout_ns) * 1e-6);
  s += fmt::format("dtg_fatal_consecutive = {}\nencoder_fatal_consecutive = {}\n",
                   f.health.dtg_fatal_consecutive, f.health.encoder_fatal_consecutive);
  s += fmt::format("encoder_fatal_uncertainty_deg = {}\n",
                   f.health.encoder_fatal_uncertainty_rad / kDeg);
  s += fmt::format("divergence_nis = {}\ndivergence_consecutive = {}\n", f.health.divergence_nis,
                   f.health.divergence_consecutive);
  s += fmt::format("max_attitude_sigma_deg = {}\n", f.health.max_attitude_sigma_rad / kDeg);
  s += "\n[firmware.guidance]\n";
  s += fmt::format("slew_max_rate_deg_s = {}\nslew_max_accel_deg_s2 = {}\n",
                   f.guidance.slew_max_rate_rad_s / kDeg, f.guidance.slew_max_accel_rad_s2 / kDeg);
  s += fmt::format("cage_gain_1_s = {}\ncage_max_rate_deg_s = {}\n", f.guidance.cage_gain_1_s,
                   f.guidance.cage_max_rate_rad_s / kDeg);
  s += fmt::format("hold_gain_1_s = {}\nhold_max_rate_deg_s = {}\n", f.guidance.hold_gain_1_s,
                   f.guidance.hold_max_rate_rad_s / kDeg);
  const fw::TuneLimits& t = f.tune;
  s += "\n[firmware.tune]\n";
  s += fmt::format("max_amplitude_N_m = {}\nmax_duration_s = {}\nmax_torque_N_m = {}\n",
                   t.max_amplitude_N_m, t.max_duration_s, t.max_torque_N_m);
  s += fmt::format("max_joint_rate_deg_s = {}\nmax_excursion_deg = {}\n",
                   t.max_joint_rate_rad_s / kDeg, t.max_excursion_rad / kDeg);
  s += fmt::format("taper_s = {}\nmultisine_period_samples = {}\n", t.taper_s,
                   t.multisine_period_samples);
  s += "\n[firmware.warm_start]\n";
  s += fmt::format("converged_sigma_deg_h = {}\nsave_period_s = {}\n",
                   f.warm_start.converged_sigma_rad_s / est::units::kDegPerHour,
                   f.warm_start.save_period_s);
  s += "\n[firmware.temperature]\n";
  s += fmt::format("compensate = {}\nmin_span_k = {}\nobserve_period_s = {}\n",
                   f.temperature.compensate, f.temperature.min_span_k,
                   f.temperature.observe_period_s);
  const platform::linux_os::RealtimeConfig& r = c.realtime;
  s += "\n[realtime]\n";
  s += fmt::format("priority = {}\nlock_memory = {}\nprefault_stack_kib = {}\n", r.fifo_priority,
                   r.lock_memory, r.prefault_stack_bytes / 1024);
  s += fmt::format("cpus = [{}]\n", fmt::join(r.cpus, ", "));
  const BoardConfig& b = c.board;
  s += "\n[board]\n";
  s += fmt::format("can_interface = \"{}\"\nspi_device = \"{}\"\nspi_clock_hz = {}\n",
                   b.can_interface, b.spi_device, b.spi_clock_hz);
  std::vector<unsigned> offsets;
  for (const auto& l : b.encoder_lines) {
    offsets.push_back(l.offset);
  }
  s += fmt::format("encoder_chip = \"{}\"\nencoder_offsets = [{}]\n",
                   b.encoder_lines.empty() ? "gpiochip0" : b.encoder_lines.front().chip,
                   fmt::join(offsets, ", "));
  s += fmt::format("encoder_lines_per_rev = {}\nencoder_has_index = {}\n", b.encoder_lines_per_rev,
                   b.encoder_has_index);
  s += fmt::format("encoder_direction = [{}]\n", fmt::join(b.encoder_direction, ", "));
  s += fmt::format("encoder_offset_deg = [{}, {}, {}]\n", b.encoder_offset_rad[0] / kDeg,
                   b.encoder_offset_rad[1] / kDeg, b.encoder_offset_rad[2] / kDeg);
  s += fmt::format("pwm_sysfs_root = \"{}\"\n", b.pwm.sysfs_root);
  s += fmt::format("pwm_az_chip = {}\npwm_az_channel = {}\npwm_el_chip = {}\npwm_el_channel = {}\n",
                   b.pwm.azimuth.chip, b.pwm.azimuth.channel, b.pwm.elevation.chip,
                   b.pwm.elevation.channel);
  s += fmt::format("pwm_period_ns = {}\n", b.pwm.azimuth.period_ns);
  s += fmt::format("pwm_az_full_scale_N_m = {}\npwm_el_full_scale_N_m = {}\n",
                   b.pwm.azimuth.full_scale_N_m, b.pwm.elevation.full_scale_N_m);
  s += fmt::format("pwm_az_inverted = {}\npwm_el_inverted = {}\n", b.pwm.azimuth.inverted,
                   b.pwm.elevation.inverted);
  return s;
}

}  // namespace gimbal::hostcfg
