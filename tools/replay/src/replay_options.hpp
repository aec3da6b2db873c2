// gimbal-replay's command line (README, docs/tools/replay.md): parsed with CLI11 through
// platform/linux/cli's parse_command_line, so that every bad command line exits 2 (0 for
// --help); every number checked (NaN, infinities, zero or negative where meaningless, absurd
// sizes refused with the option's name); options that do not go together refused
// (--golden with --write-golden, --check-converged with --check-running, --min-reduction
// without --check-converged).
#pragma once

#include <string>
#include <variant>

namespace gimbal::replaycli {

enum class Command { kEstimator, kMotion, kTelemetry, kRetime };

struct ReplayOptions {
  Command command = Command::kEstimator;
  std::string capture;
  std::string config;
  std::string out_dir;  ///< retime: the retimed capture
  bool quiet = false;
  bool plots = false;
  // estimator
  std::string golden;
  std::string write_golden;
  double interval_s = 0.1;
  // motion
  double duration_s = 0.0;  ///< 0: the track's length
  double window_s = -1.0;   ///< < 0: the track's default
  // telemetry
  double check_sigma = 0.0;  ///< 0: no convergence check
  double min_reduction = 5.0;
  bool check_running = false;
  bool realtime_capture = false;
  // retime
  double start_at_unix_s = 0.0;
  bool keep_all = false;
  double lead_s = 0.0;  ///< < 0: no lead-in frame
  std::string iface = "can0";
};

/// The options, or the exit status when the program must stop (2 bad, 0 --help).
[[nodiscard]] std::variant<ReplayOptions, int> parse_replay_options(int argc,
                                                                    const char* const* argv);

}  // namespace gimbal::replaycli
