// The options that make a GMB_CmdTune (docs/tuning.md), shared by `gimbal-sim --tune-at` and
// `gimbal-tune command`, so that the two take the same names, defaults and ranges.
//
// add_tune_command_options(app, t, "--tune-", needs) adds --tune-axis, --tune-kind,
// --tune-amplitude, --tune-f-start, --tune-f-end and --tune-duration (with prefix "--":
// --axis, ... ), each needing `needs` when it is given. The ranges are the frame's own
// (drivers/can/command_messages.hpp), so a value the options accept is encoded unclamped; the
// firmware then checks it against its [firmware.tune] limits and the excitation's rules.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "gimbal/drivers/can/command_messages.hpp"
#include "gimbal/platform/linux/number_checks.hpp"

namespace gimbal::platform::linux_os {

struct TuneCommandOptions {
  std::string axis = "elevation";  ///< azimuth or elevation
  std::string kind = "sweep";      ///< sweep, multisine or prbs
  drivers::can::CmdTune command{.axis = 1,
                                .kind = 0,
                                .start = true,
                                .amplitude_N_m = 0.5,
                                .f_start_hz = 1.0,
                                .f_end_hz = 300.0,
                                .duration_s = 30.0};

  /// The command with axis and kind resolved from their names.
  [[nodiscard]] drivers::can::CmdTune resolved() const {
    drivers::can::CmdTune c = command;
    c.axis = axis == "azimuth" ? 0U : 1U;
    c.kind = kind == "sweep" ? 0U : (kind == "multisine" ? 1U : 2U);
    return c;
  }
};

inline void add_tune_command_options(CLI::App& app, TuneCommandOptions& t,
                                     const std::string& prefix, CLI::Option* needs) {
  const std::string with = needs != nullptr ? "with " + needs->get_name() + ": " : "";
  auto need = [&](CLI::Option* o) {
    if (needs != nullptr) {
      o->needs(needs);
    }
  };
  need(app.add_option(prefix + "axis", t.axis, with + "azimuth or elevation")
           ->check(CLI::IsMember({"azimuth", "elevation"})));
  need(app.add_option(prefix + "kind", t.kind, with + "sweep, multisine or prbs")
           ->check(CLI::IsMember({"sweep", "multisine", "prbs"})));
  need(app.add_option(prefix + "amplitude", t.command.amplitude_N_m, with + "N m (default 0.5)")
           ->check(finite_in(1e-3, 32.0)));
  need(app.add_option(prefix + "f-start", t.command.f_start_hz, with + "Hz (default 1)")
           ->check(finite_in(0.05, 204.0)));
  need(app.add_option(prefix + "f-end", t.command.f_end_hz, with + "Hz (default 300)")
           ->check(finite_in(1.0, 1023.0)));
  need(app.add_option(prefix + "duration", t.command.duration_s, with + "s (default 30)")
           ->check(finite_in(1.0, 1023.0)));
}

}  // namespace gimbal::platform::linux_os
