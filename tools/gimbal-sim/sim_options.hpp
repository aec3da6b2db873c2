// gimbal-sim's command line: the options, their checks and which go together.
//
// Every number is checked before anything runs (platform/linux/cli's validators: NaN, the
// infinities, zero, signs, base prefixes and 64-bit overflow refused), and every bad command
// line is exit status 2 with CLI11's message (parse_command_line). Options that cannot go
// together are refused rather than ignored:
//   - --can (the real-time companion) runs no simulation: --runs, --threads, --out,
//     --bias-estimation and --record-iface do not apply to it;
//   - --start-at, --check and --telemetry-json apply only with --can; --check-max-sigma and
//     --check-min-reduction only with --check;
//   - --truth-rates only for a simulation (not --can, not --record);
//   - --record-iface only with --record; --record runs one run (no --runs, no --threads),
//     with bias estimation on or off (not both).
// Host-only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "can_companion.hpp"
#include "record_lockstep.hpp"

namespace gimbal::simcli {

struct SimOptions {
  std::vector<std::string> config_paths;  ///< --config, in order: each overlays the last
  std::optional<double> duration_s;       ///< overrides scenario.duration_s
  std::optional<std::uint64_t> seed;      ///< overrides scenario.seed
  std::string bias_mode = "both";         ///< "on", "off" or "both"
  std::size_t runs = 1;
  unsigned threads = 1;
  std::string out_dir = "out/gimbal-sim";
  bool no_plots = false;
  bool print_config = false;
  bool quiet = false;
  bool truth_rates = false;         ///< --truth-rates: truth_rates_<mode>.csv at the inner rate
  companion::CompanionOptions can;  ///< can.interface empty: no --can
  std::string record_path;
  std::string record_iface = "can0";
  std::optional<companion::TuneCommandAt> tune;  ///< --tune-at and its --tune-* values
};

/// The options, or the exit status to end with (0 after --help, 2 after a bad command line).
[[nodiscard]] std::variant<SimOptions, int> parse_sim_options(int argc, const char* const* argv);

}  // namespace gimbal::simcli
