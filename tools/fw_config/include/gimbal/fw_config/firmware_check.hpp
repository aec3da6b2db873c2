// What gimbal-fw's start would refuse, found when the file is loaded and named by TOML key.
//
// load_host_config_*() calls check_firmware() last, so a file that passes loads into a config
// Firmware::start() accepts (and `gimbal-fw --print-config` refuses what the start would). It
// builds the firmware config the board would run (firmware_config_for_board()) and asks the
// firmware's own checks, never a copy of their rules:
//   - the scenario's inner and estimator rates must be whole numbers of Hz (the firmware's
//     rates are integers: 1000.4 Hz would run at 1000 Hz);
//   - fw::validate() with the Linux tick waiter's shortest period; ConfigProblem::field is
//     mapped to the key that sets it (rates.inner_hz, dtg.odr, dtg.filter and
//     joint_rate_cutoff_hz to scenario.inner_rate_hz; rates.telemetry_hz to
//     firmware.telemetry_hz; ...). A field no key sets is named as the firmware's field;
//   - the guidance's and the health monitor's configure(): the key is the one whose default
//     makes the section acceptable again (e.g. firmware.guidance.cage_gain_1_s: the guidance
//     needs cage_gain_1_s * 0.1 s <= 1).
// The message is "<source>: <key>: <reason>". The DTG rate of --platform sim (the simulated
// board's) follows the same rule as the board's: an output rate whose period is a multiple of
// the inner period.
#pragma once

#include <expected>
#include <string>
#include <string_view>

#include "gimbal/fw_config/host_config.hpp"

namespace gimbal::hostcfg {

[[nodiscard]] std::expected<void, std::string> check_firmware(const HostConfig& c,
                                                              std::string_view source);

/// The TOML key that sets a fw::ConfigProblem field (nullptr: no key sets it).
[[nodiscard]] const char* toml_key_of_firmware_field(std::string_view field);

}  // namespace gimbal::hostcfg
