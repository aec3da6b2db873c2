// What gimbal-fw (the board) and gimbal-fw-sim (the simulated platform) share: the command
// line, the config, the real-time set-up, the run's end (--duration on CLOCK_MONOTONIC or
// SIGINT/SIGTERM), the tick loop and the end-of-run report (docs/firmware/app.md, "gimbal-fw").
//
// Each program is a Platform (its name for --platform, and its run); run_program() does the
// rest. Both take the same command line, so that a command runs on either with only the
// program's name changed; each refuses the other's --platform, naming the other program. Exit
// status: 0 done, 1 a run-time failure (a device, a file), 2 a bad command line or config (refused
// before anything runs), 3 a --check failed.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <expected>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "gimbal/capture/file_recording.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/tick_waiter.hpp"
#include "gimbal/platform/linux/file_slots.hpp"

namespace gimbal::app {

struct Options {
  std::vector<std::string> config_paths;  ///< --config, in order: each overlays the last
  std::string platform;
  std::string can;
  double duration_s = 0.0;
  double start_at_unix_s = 0.0;
  bool print_config = false;
  bool quiet = false;
  std::string stats_json;
  double check_bias_error_deg_h = 0.0;   ///< sim: fail when the final bias error exceeds it
  double check_bias_error_sigmas = 0.0;  ///< sim: ... or exceeds this many of its own sigmas
  unsigned trace_ins = 0;                ///< sim: print the first N INS samples against the truth
  std::string record;                    ///< capture file for the CAN traffic ("" = none)
  std::string param_store;               ///< the parameter store's directory ("" = none)
  bool save_params = false;              ///< save the running parameters at an orderly end
};

class Platform {
 public:
  virtual ~Platform() = default;
  /// "linux" or "sim": the one value of --platform this program runs.
  [[nodiscard]] virtual const char* name() const = 0;
  /// The program's name and the other platform's, for the message that points to it.
  [[nodiscard]] virtual const char* program() const = 0;
  [[nodiscard]] virtual const char* other_program() const = 0;
  /// Reads what the platform needs from the config file beyond the host config (the
  /// simulated world's sections); the reason when the file is refused.
  [[nodiscard]] virtual std::expected<void, std::string> load(const Options& /*o*/) { return {}; }
  /// The effective config as TOML (--print-config): every key this program reads.
  [[nodiscard]] virtual std::string config_toml(const hostcfg::HostConfig& hc) const;
  [[nodiscard]] virtual int run(const Options& o, const hostcfg::HostConfig& hc) = 0;
};

/// Parses the command line, loads the config, sets up real time and the signals, runs p.
[[nodiscard]] int run_program(int argc, char** argv, Platform& p);

/// The run's end: the stop request (a signal, or what stop() asked), or stop_at_ns on the
/// platform clock (0: none).
struct RunEnd {
  std::uint64_t stop_at_ns = 0;
  [[nodiscard]] bool reached(std::uint64_t now_ns) const;
};
/// --duration seconds after now on the platform clock (none for 0).
[[nodiscard]] RunEnd run_end(const Options& o, hal::MonotonicClock& clock);
/// Ends the run at the next check (an error in the loop's after-tick work).
void stop();
/// The flag the signal handler sets (for a waiter that gives up its wait on it).
[[nodiscard]] const std::atomic<bool>* stop_flag();

/// Starts the firmware; 0, or the exit status with the reason on stderr.
[[nodiscard]] int start_firmware(fw::Firmware& f, const fw::FirmwareConfig& c,
                                 std::uint64_t min_period_ns);

/// Ticks the firmware until the run's end (the duration on the clock, or a signal); the
/// waiter may end a wait early for the same reasons. exit_ns: the clock when the loop ended.
template <class AfterTick>
[[nodiscard]] int run_loop(fw::Firmware& f, hal::TickWaiter& waiter, hal::MonotonicClock& clock,
                           const RunEnd& end, std::uint64_t& ticks, std::uint64_t& exit_ns,
                           AfterTick&& after_tick) {
  int rc = 0;
  while (!end.reached(clock.now_ns())) {
    auto r = f.scheduler().run_once(waiter, clock);
    if (!r) {
      if (end.reached(clock.now_ns())) {
        break;  // the waiter gave up its wait for the run's end
      }
      std::fprintf(stderr, "gimbal-fw: scheduler: %s\n", fw::to_string(r.error()));
      rc = 1;
      break;
    }
    ++ticks;
    after_tick();
  }
  exit_ns = clock.now_ns();
  return rc;
}

/// The parameter store of --param-store (nullopt without it), its slots no larger than the
/// firmware reads.
[[nodiscard]] std::optional<platform::linux_os::FileSlots> open_param_store(const Options& o);

/// The warm start's bias store in the same folder (bias0.bin, bias1.bin; nullopt without
/// --param-store).
[[nodiscard]] std::optional<platform::linux_os::FileSlots> open_bias_store(const Options& o);

/// The platform's store writer (fw::FirmwareDevices::store_writer): a thread that calls
/// Firmware::service_store() every 10 ms, so that no task waits for an fsync. stop() (or the
/// destructor) joins it and writes what the last tick asked for.
class StoreWriter {
 public:
  explicit StoreWriter(fw::Firmware& f);
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;
  ~StoreWriter();
  void stop();

 private:
  void loop();
  fw::Firmware& f_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// At an orderly end (after StoreWriter::stop()): the bias estimate saved when the warm-start
/// policy allows it (converged, a wall-clock time), and said; nothing without --param-store.
void save_bias_at_end(const Options& o, fw::Firmware& f);

/// --save-params at an orderly end: saves and says so; 1 when the save failed, else 0.
[[nodiscard]] int save_params_at_end(const Options& o, fw::Firmware& f);

/// The end-of-run report: printed (unless --quiet) and written (--stats-json); truth: the
/// simulated platform's, added as "truth". 0, or 1 when --stats-json cannot be written.
[[nodiscard]] int finish(const Options& o, const fw::Firmware& f, std::uint64_t ticks,
                         std::uint64_t exit_ns, capture::FileRecording& rec,
                         const std::optional<nlohmann::json>& truth);

}  // namespace gimbal::app
