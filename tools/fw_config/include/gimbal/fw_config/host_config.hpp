// The gimbal-fw config file (docs/config.md, "gimbal-fw"): one TOML document that holds the
// gimbal's sections (config::GimbalConfig: [scenario]'s rates and latitude, [plant],
// [estimator], [fusion], [controller]) and three sections of the firmware process:
//
//   [firmware]   task rates beyond the inner and estimator ones, overrun policy, CAN budget,
//                health, guidance, tune, warm start and temperature ([firmware.*]): the keys
//                of firmware_schema.hpp, which are the firmware's parameters too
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
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/platform/linux/gpiod_edge_source.hpp"
#include "gimbal/platform/linux/pwm_torque_output.hpp"
#include "gimbal/platform/linux/realtime.hpp"

namespace gimbal::hostcfg {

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
  /// [firmware]'s keys (firmware_schema.hpp) with the defaults; its other fields are not read:
  /// firmware_config_for_board() takes them from the gimbal's sections and [board].
  fw::FirmwareConfig firmware;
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
/// Copies the [firmware] keys of from (firmware_schema.hpp) into to, after the platform filled
/// the rest of it.
void apply_firmware_section(const fw::FirmwareConfig& from, fw::FirmwareConfig& to);

}  // namespace gimbal::hostcfg
