#include "replay_options.hpp"

#include <CLI/CLI.hpp>

#include "gimbal/capture/frame.hpp"
#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/number_checks.hpp"

namespace gimbal::replaycli {

namespace {

namespace lx = platform::linux_os;

/// An interface name a capture line can carry (the capture writer's own rule, frame.hpp).
CLI::Validator capture_iface() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        capture::CaptureFrame f;
        f.iface = s;
        return capture::check_frame(f) == capture::FormatError::kNone
                   ? std::string{}
                   : "'" + s +
                         "' is not an interface name a capture line can carry (1 to 15 "
                         "printable characters, no blank)";
      },
      "IFACE");
}

void add_common(CLI::App& sub, ReplayOptions& o) {
  sub.add_option("capture", o.capture, "candump log file (docs/protocols/capture.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option("--config", o.config, "TOML config (as gimbal-fw takes; default: built-in)")
      ->check(CLI::ExistingFile);
  auto* out = sub.add_option("--out", o.out_dir, "output folder (summary.json, CSV)");
  sub.add_flag("--plots", o.plots, "with --out: also the PNGs (tools/plot/gimbal-plot)")
      ->needs(out);
  sub.add_flag("--quiet", o.quiet, "no summary on stdout");
}

}  // namespace

std::variant<ReplayOptions, int> parse_replay_options(int argc, const char* const* argv) {
  CLI::App app{"gimbal-replay: lock-step replay of CAN captures"};
  app.require_subcommand(1);
  ReplayOptions o;

  CLI::App* est = app.add_subcommand(
      "estimator", "the firmware's estimator again on a capture's INS frames and estimator inputs");
  add_common(*est, o);
  auto* golden = est->add_option("--golden", o.golden,
                                 "compare the state history with this golden file (exit 3)")
                     ->check(CLI::ExistingFile);
  auto* write_golden =
      est->add_option("--write-golden", o.write_golden, "write the state history as a golden file");
  golden->excludes(write_golden);
  est->add_option("--golden-interval", o.interval_s, "seconds between golden rows (default 0.1)")
      ->check(lx::finite_in(1e-6, 1e6));

  CLI::App* mot = app.add_subcommand(
      "motion", "the capture's INS frames as the simulated vehicle motion, in closed loop");
  add_common(*mot, o);
  mot->add_option("--duration", o.duration_s, "at most this many seconds (default: the track)")
      ->check(lx::finite_positive(1e7));
  mot->add_option("--smoothing-window", o.window_s,
                  "seconds of the attitude smoothing, 0 .. 10 (default 0.15; docs/config.md)")
      ->check(lx::finite_in(0.0, 10.0));

  CLI::App* tlm = app.add_subcommand("telemetry", "the gimbal's telemetry in a capture, decoded");
  add_common(*tlm, o);
  auto* converged =
      tlm->add_option("--check-converged", o.check_sigma,
                      "exit 3 unless the telemetry ends in STABILIZE, aligned, with the DTG-axis "
                      "bias sigmas below this (deg/h) and --min-reduction times below the first "
                      "reported")
          ->check(lx::finite_positive(1e6));
  tlm->add_option("--min-reduction", o.min_reduction,
                  "with --check-converged: the end sigmas at least this many times below the "
                  "first reported after alignment (default 5)")
      ->check(lx::finite_in(1.0, 1e6))
      ->needs(converged);
  tlm->add_flag("--check-running", o.check_running,
                "exit 3 unless the telemetry ends in STABILIZE, aligned, for at least 1 s")
      ->excludes(converged);
  tlm->add_flag("--realtime-capture", o.realtime_capture,
                "the capture was stamped with CLOCK_REALTIME (candump) on this machine since its "
                "boot: move it to CLOCK_MONOTONIC, so that the INS frames' delays are true");

  CLI::App* rt = app.add_subcommand(
      "retime", "move a capture to a new scenario epoch for real-time replay with canplayer");
  rt->add_option("capture", o.capture, "capture with a scenario_epoch_us in its metadata")
      ->required()
      ->check(CLI::ExistingFile);
  rt->add_option("--out", o.out_dir, "the retimed capture (and its metadata, FILE.meta)")
      ->required();
  rt->add_option("--start-at", o.start_at_unix_s,
                 "scenario t = 0 as a Unix time (as given to gimbal-fw --start-at), in this "
                 "machine's boot")
      ->required()
      ->check(lx::finite_in(1.0, lx::kMaxUnixS));
  rt->add_flag("--keep-all", o.keep_all, "keep the gimbal's own frames too");
  rt->add_option("--lead-in", o.lead_s,
                 "seconds after now for the lead-in frame that starts canplayer's clock, up to "
                 "3600 (negative: none)")
      ->check(lx::finite_in(-1e9, 3600.0));
  rt->add_option("--iface", o.iface, "interface name written in the lines")->check(capture_iface());

  if (auto status = lx::parse_command_line(app, argc, argv)) {
    return *status;
  }
  o.command = est->parsed()   ? Command::kEstimator
              : mot->parsed() ? Command::kMotion
              : tlm->parsed() ? Command::kTelemetry
                              : Command::kRetime;
  return o;
}

}  // namespace gimbal::replaycli
