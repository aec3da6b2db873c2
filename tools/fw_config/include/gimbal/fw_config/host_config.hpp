// The gimbal-fw config file (docs/config.md, "gimbal-fw"): one TOML document that holds the
// gimbal's sections (config::GimbalConfig: [scenario]'s rates and latitude, [plant],
// [estimator], [fusion], [controller]) and three sections of the firmware process:
//
//   [firmware]   task rates beyond the inner and estimator ones, overrun policy, CAN budget,
//                health thresholds ([firmware.health]) and guidance gains ([firmware.guidance])
//   [realtime]   SCHED_FIFO priority, mlockall, stack prefault, CPU affinity
//   [board]      the devices of --platform linux: CAN interface, spidev, GPIO lines of the
//                encoders, PWM channels of the amplifiers
//
// Every key is optional (defaults: the paper's gimbal, the reference board's map); unknown
// keys, wrong types and values out of range are refused with the key and the line. The same
// file may hold the simulated world's sections ([sensors], [verdict], [faults], the rest of
// [scenario]): this reader leaves them to gimbal-sim's (gimbal-fw-sim reads both), so the
// board's binary holds no simulator code.
// Host/board Linux code (toml++, exceptions allowed).
#pragma once

#include <cstdint>
#include <expected>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/firmware/app/firmware_config.hpp"
#include "gimbal/platform/linux/gpiod_edge_source.hpp"
#include "gimbal/platform/linux/pwm_torque_output.hpp"
#include "gimbal/platform/linux/realtime.hpp"

namespace gimbal::hostcfg {

/// What [firmware] sets on top of the firmware config derived from the scenario.
struct FirmwareSettings {
  std::uint32_t telemetry_hz = 50;
  std::uint32_t health_hz = 10;
  fw::OverrunPolicy overrun_policy = fw::OverrunPolicy::kSkip;
  std::uint32_t fatal_consecutive_overruns = 10;
  /// A tick that wakes this late is a stalled loop, fatal at once (ms; 0: never).
  double fatal_tick_lateness_ms = 100.0;
  std::uint32_t can_rx_budget_per_tick = 16;
  bool publish_estimator_inputs = true;
  /// The oldest INS validity time the receiver accepts, before its receive time (ms): the
  /// INS's latency budget. The estimator fuses late samples at their validity time while they
  /// are inside its history ([fusion] history_steps estimator periods).
  double ins_max_age_ms = 50.0;
  fw::HealthConfig health{};
  fw::GuidanceConfig guidance{};
  fw::TuneLimits tune{};  ///< [firmware.tune]: a tuning run's limits (docs/tuning.md)
  /// [firmware.warm_start]: when the bias estimate is saved for the next power-on
  /// (docs/firmware/app.md, "Warm start").
  fw::WarmStartPolicy warm_start{};
  /// [firmware.temperature]: the DTG temperature model (docs/estimator.md, "Temperature").
  fw::TemperaturePolicy temperature{};
};

/// --platform linux devices (the reference board's map by default; docs/board.md).
struct BoardConfig {
  std::string can_interface = "can0";
  std::string spi_device = "/dev/spidev0.0";
  std::uint32_t spi_clock_hz = 4'000'000;
  /// Nine lines: A, B, index of the base, azimuth and elevation encoders, in that order.
  std::vector<platform::gpiod::GpiodLineConfig> encoder_lines;
  std::uint32_t encoder_lines_per_rev = 10000;
  bool encoder_has_index = true;
  std::array<int, 3> encoder_direction = {1, 1, 1};
  std::array<double, 3> encoder_offset_rad = {0.0, 0.0, 0.0};
  platform::linux_os::PwmTorqueConfig pwm{};
};

struct HostConfig {
  config::GimbalConfig gimbal;
  FirmwareSettings firmware;
  BoardConfig board;
  platform::linux_os::RealtimeConfig realtime;
};

[[nodiscard]] HostConfig default_host_config();
[[nodiscard]] std::expected<HostConfig, std::string> load_host_config_string(
    std::string_view toml_text, std::string_view source_name = "<string>");
[[nodiscard]] std::expected<HostConfig, std::string> load_host_config_string(
    std::string_view toml_text, std::string_view source_name, const HostConfig& base);
[[nodiscard]] std::expected<HostConfig, std::string> load_host_config_file(
    const std::filesystem::path& path);
/// The files overlaid in order on default_host_config() (none: the defaults), each validated.
[[nodiscard]] std::expected<HostConfig, std::string> load_host_config_files(
    std::span<const std::string> paths);
/// The three host sections as TOML (the gimbal's are config::gimbal_to_toml()).
[[nodiscard]] std::string host_sections_to_toml(const HostConfig& c);

/// The firmware's config for --platform linux: rates and models from the gimbal's sections,
/// drivers from [board], the rest from [firmware].
[[nodiscard]] fw::FirmwareConfig firmware_config_for_board(const HostConfig& c);
/// Applies [firmware] to a firmware config (after the platform filled the drivers).
void apply_firmware_settings(const FirmwareSettings& s, fw::FirmwareConfig& f);

}  // namespace gimbal::hostcfg
