#include "sim_options.hpp"

#include <algorithm>
#include <iostream>
#include <limits>
#include <thread>

#include <CLI/CLI.hpp>

#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/number_checks.hpp"
#include "gimbal/platform/linux/tune_command_options.hpp"

namespace gimbal::simcli {

namespace {

namespace lx = platform::linux_os;

/// A Unix time whose CLOCK_MONOTONIC nanoseconds fit in 63 bits (up to the year 2096).
constexpr double kMaxUnixTimeS = 4e9;

/// What candump writes as the interface of a capture line: 1 to 15 characters (IFNAMSIZ - 1)
/// that are neither blank nor part of the line's syntax.
CLI::Validator interface_name() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const bool ok = !s.empty() && s.size() <= 15 &&
                        s.find_first_not_of(
                            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                            "0123456789_.-") == std::string::npos;
        return ok ? std::string{}
                  : "'" + s + "' is not an interface name (1 to 15 of A-Z a-z 0-9 _ . -)";
      },
      "IFACE");
}

}  // namespace

std::variant<SimOptions, int> parse_sim_options(int argc, const char* const* argv) {
  CLI::App app{
      "gimbal-sim: the two-axis gimbal, its gyro-bias estimation filter and its "
      "stabilization loop in closed loop on the paper's scenario"};
  SimOptions o;
  o.threads = std::max(1U, std::thread::hardware_concurrency());
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  app.add_option("--config", o.config_paths,
                 "TOML config overlaid on the built-in paper scenario (repeat it: each file "
                 "overlays the ones before, e.g. a gimbal-tune overlay)")
      ->check(CLI::ExistingFile)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  auto* duration =
      app.add_option("--duration", duration_s, "simulated time in seconds (overrides the config)")
          ->check(lx::finite_positive());
  auto* seed_opt = app.add_option("--seed", seed, "first random seed (overrides the config)")
                       ->check(lx::decimal_in(0, std::numeric_limits<std::int64_t>::max()));
  auto* bias =
      app.add_option("--bias-estimation", o.bias_mode,
                     "on: filter fed back; off: not fed back (paper Fig. 4); both: one run of each")
          ->check(CLI::IsMember({"on", "off", "both"}));
  auto* runs =
      app.add_option("--runs", o.runs, "Monte Carlo runs per mode, seeds seed, seed+1, ...")
          ->check(lx::decimal_in(1, 100000));
  auto* threads = app.add_option("--threads", o.threads, "worker threads for --runs")
                      ->check(lx::decimal_in(1, 256));
  auto* out = app.add_option("--out", o.out_dir, "output folder (summary.json, CSV series, plots)");
  app.add_flag("--no-plots", o.no_plots, "do not run the plot script");
  app.add_flag("--print-config", o.print_config, "print the effective config as TOML and exit");
  app.add_flag("--quiet", o.quiet, "no progress line");
  auto* truth_rates = app.add_flag(
      "--truth-rates", o.truth_rates,
      "also write truth_rates_<mode>.csv: the true sight and base rates at the inner rate, for "
      "gimbal-tune report --truth (the first seed's run)");
  auto* can =
      app.add_option("--can", o.can.interface,
                     "real-time companion of gimbal-fw: send the scenario's INS on this CAN "
                     "interface and read the telemetry back")
          ->check(interface_name());
  app.add_option("--start-at", o.can.start_at_unix_s,
                 "with --can: scenario t = 0 as a Unix time (give gimbal-fw the same)")
      ->check(lx::finite_in(0.0, kMaxUnixTimeS))
      ->needs(can);
  auto* check = app.add_flag("--check", o.can.check,
                             "with --can: fail unless the telemetry shows the biases converged "
                             "and the timing")
                    ->needs(can);
  app.add_option("--check-max-sigma", o.can.max_bias_sigma_deg_h,
                 "with --check: both bias sigmas must end below this, deg/h")
      ->check(lx::finite_positive())
      ->needs(check);
  app.add_option("--check-min-reduction", o.can.min_reduction,
                 "with --check: ... and this many times below the first ones reported")
      ->check(lx::finite_in(1.0, 1000.0))
      ->needs(check);
  app.add_option("--telemetry-json", o.can.json_path, "with --can: write what was received")
      ->needs(can);
  auto* record = app.add_option(
      "--record", o.record_path,
      "write a CAN capture (candump -l format): with --can, what is sent and received; "
      "without, run the scenario through the firmware in lock-step and write every frame on "
      "its bus (bias estimation as --bias-estimation on|off)");
  auto* record_iface = app.add_option("--record-iface", o.record_iface,
                                      "interface name written in a lock-step capture's lines")
                           ->check(interface_name())
                           ->needs(record);
  double tune_at_s = 0.0;
  lx::TuneCommandOptions tune;
  auto* tune_at = app.add_option("--tune-at", tune_at_s,
                                 "with --record: send a GMB_CmdTune at this scenario time, s "
                                 "(a tuning run; docs/tuning.md)")
                      ->check(lx::finite_in(0.0, 1e6))
                      ->needs(record);
  lx::add_tune_command_options(app, tune, "--tune-", tune_at);
  truth_rates->excludes(record);
  for (CLI::Option* simulation_only : {runs, threads, out, bias, record_iface, truth_rates}) {
    can->excludes(simulation_only);
  }
  runs->excludes(record);
  threads->excludes(record);

  if (auto status = lx::parse_command_line(app, argc, argv)) {
    return *status;
  }
  if (!record->empty() && can->empty() && o.bias_mode == "both" && !bias->empty()) {
    std::cerr << "--bias-estimation both: --record runs through the firmware once, with bias "
                 "estimation on or off\nRun with --help for more information.\n";
    return lx::kExitBadCommandLine;
  }
  if (!duration->empty()) {
    o.duration_s = duration_s;
  }
  if (!tune_at->empty()) {
    o.tune = companion::TuneCommandAt{.at_s = tune_at_s, .command = tune.resolved()};
  }
  if (!seed_opt->empty()) {
    o.seed = seed;
  }
  return o;
}

}  // namespace gimbal::simcli
