// gimbal-fw: the firmware as a Linux process (docs/firmware/app.md, "gimbal-fw").
//
//   --platform sim    the simulated DTG, encoders, amplifiers and plant in this process
//                     (tools/lockstep SimBoard), in real time on CLOCK_MONOTONIC; the INS and
//                     the host on the CAN interface given by --can (e.g. vcan0: gimbal-sim
//                     --can vcan0 sends the scenario's INS), or, without --can, on a simulated
//                     wire in process with the scenario's INS model
//   --platform linux  the board's devices from the config's [board] section; a device that is
//                     missing stops the start with its name
//
// Both run the same firmware/app on the same scheduler, with the real-time set-up of
// [realtime] (a warning, not a failure, where the process lacks the rights). The run ends
// --duration seconds of CLOCK_MONOTONIC after the firmware started, or on SIGINT/SIGTERM,
// however slow the ticks are (the simulated world is moved in slices that look at both), and
// prints (and with --stats-json writes) the loop timing, the estimator's state, every health
// counter, and how long the stop took. Exit status: 0 done, 1 a run-time failure (a device, a
// file), 2 a bad command line or config (refused before anything runs), 3 a --check failed.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "board_devices.hpp"
#include "gimbal/capture/file_recording.hpp"
#include "gimbal/closed_loop/truth_figures.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/lockstep/real_time_world_waiter.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/gpiod_edge_source.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/number_checks.hpp"
#include "gimbal/platform/linux/pwm_torque_output.hpp"
#include "gimbal/platform/linux/realtime.hpp"
#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "gimbal/platform/linux/spidev_device.hpp"
#include "gimbal/platform/linux/tick_waiter.hpp"
#include "service.hpp"

namespace {

using namespace gimbal;  // NOLINT(google-build-using-namespace): a main file
namespace lx = platform::linux_os;

constexpr double kMaxDurationS = 366.0 * 86400.0;

std::atomic<bool> g_stop{false};
/// CLOCK_MONOTONIC when the stop was asked for (a signal, or the duration's end), for the
/// report's stop latency. clock_gettime is async-signal-safe.
std::atomic<std::uint64_t> g_stop_asked_ns{0};
void on_signal(int /*sig*/) {
  if (!g_stop.exchange(true)) {
    g_stop_asked_ns.store(lx::monotonic_ns());
  }
}

struct Options {
  std::string config_path;
  std::string platform = "sim";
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
};

/// The run's end: the stop request, or stop_at_ns on the platform clock (0: none).
struct RunEnd {
  std::uint64_t stop_at_ns = 0;
  [[nodiscard]] bool reached(std::uint64_t now_ns) const {
    if (g_stop.load()) {
      return true;
    }
    if (stop_at_ns != 0 && now_ns >= stop_at_ns) {
      std::uint64_t none = 0;
      (void)g_stop_asked_ns.compare_exchange_strong(none, stop_at_ns);
      return true;
    }
    return false;
  }
};

/// The stop's latency: from the request (or the duration's end) to the loop's exit, in s.
double stop_latency_s(std::uint64_t exit_ns) {
  const std::uint64_t asked = g_stop_asked_ns.load();
  return asked != 0 && exit_ns >= asked ? static_cast<double>(exit_ns - asked) * 1e-9 : 0.0;
}

double us(double ns) { return ns * 1e-3; }

nlohmann::json timing_json(const fw::TimingStats& t) {
  return {{"count", t.count},
          {"min_us", us(static_cast<double>(t.count > 0 ? t.min_ns : 0))},
          {"mean_us", us(t.mean_ns())},
          {"p50_us", us(static_cast<double>(t.percentile_ns(50.0)))},
          {"p99_us", us(static_cast<double>(t.percentile_ns(99.0)))},
          {"max_us", us(static_cast<double>(t.max_ns))}};
}

/// What the process reports at the end (and the optional truth of the sim platform).
nlohmann::json report(const fw::Firmware& f, std::uint64_t ticks, const lockstep::SimBoard* board) {
  const fw::Scheduler& s = f.scheduler();
  const est::AttitudeBiasEkf& ekf = f.estimator().ekf();
  const fw::FirmwareCounters& c = f.counters();
  const fw::HealthCounters& h = f.health().counters();
  nlohmann::json j;
  j["ticks"] = ticks;
  j["mode"] = fw::to_string(f.mode());
  j["aligned"] = f.aligned();
  j["last_transition"] = fw::to_string(f.modes().last_reason());
  const char* fatal = f.health().reactions().fatal_reason;
  j["fatal_reason"] = fatal != nullptr ? fatal : "";
  j["timing"] = {{"lateness", timing_json(s.lateness())},
                 {"inner_exec", timing_json(s.task_exec(fw::Firmware::kInnerTask))},
                 {"estimator_exec", timing_json(s.task_exec(fw::Firmware::kEstimatorTask))},
                 {"telemetry_exec", timing_json(s.task_exec(fw::Firmware::kTelemetryTask))},
                 {"health_exec", timing_json(s.task_exec(fw::Firmware::kHealthTask))},
                 {"overruns", s.counters().overruns},
                 {"skipped_ticks", s.counters().skipped_ticks},
                 {"max_consecutive_overruns", s.counters().max_consecutive_overruns},
                 {"stalls", s.counters().stalls},
                 {"late_task_runs", s.counters().late_task_runs},
                 {"fatal_overrun", s.fatal_overrun()}};
  const est::Vec3 b = ekf.bias_rad_s() / est::units::kDegPerHour;
  const est::Vec3 bs = ekf.bias_sigma_rad_s() / est::units::kDegPerHour;
  j["estimator"] = {
      {"bias_deg_h", {b.x(), b.y(), b.z()}},         {"bias_sigma_deg_h", {bs.x(), bs.y(), bs.z()}},
      {"fused", f.estimator().counters().fused},     {"gated", f.estimator().counters().gated},
      {"too_old", f.estimator().counters().too_old}, {"aligns", c.aligns}};
  const drivers::can::RxCounters& rx = f.receiver().counters();
  j["can"] = {{"frames_read", c.can_frames_read}, {"tx_frames", c.tx_frames},
              {"tx_failures", c.tx_failures},     {"ins_samples", c.ins_samples},
              {"rx_rejected", rx.rejected()},     {"rx_stale", rx.stale},
              {"rx_future", rx.future},           {"rx_counter_jumps", rx.counter_jump},
              {"rx_frames_lost", rx.frames_lost}, {"ins_unusable", c.ins_unusable}};
  nlohmann::json health = nlohmann::json::object();
  fw::for_each_counter(h, [&](const char* name, std::uint32_t v) { health[name] = v; });
  j["health"] = health;
  j["firmware"] = {{"inner_runs", c.inner_runs},
                   {"estimator_runs", c.estimator_runs},
                   {"telemetry_runs", c.telemetry_runs},
                   {"health_runs", c.health_runs},
                   {"can_budget_exhausted", c.can_budget_exhausted},
                   {"ins_queue_overflows", c.ins_queue_overflows},
                   {"commands_accepted", c.commands_accepted},
                   {"commands_rejected", c.commands_rejected},
                   {"bias_resets", c.bias_resets},
                   {"driver_restarts", c.driver_restarts},
                   {"can_recoveries", c.can_recoveries},
                   {"torque_failures", c.torque_failures},
                   {"dtg_held_ticks", c.dtg_held_ticks},
                   {"encoder_held_ticks", c.encoder_held_ticks},
                   {"stabilizer_bad_input", c.stabilizer_bad_input}};
  if (board != nullptr) {
    const Eigen::Vector2d bt = board->dtg_bias_rad_s() / est::units::kDegPerHour;
    j["truth"] = {{"dtg_bias_deg_h", {bt.x(), bt.y()}},
                  {"bias_error_deg_h", {b.y() - bt.x(), b.z() - bt.y()}},
                  {"scenario_time_s", board->scenario_time_s()}};
  }
  return j;
}

void print_report(const nlohmann::json& j) {
  const auto& t = j["timing"];
  auto line = [](const char* name, const nlohmann::json& x) {
    std::printf("  %-15s mean %8.2f us  p99 %8.2f us  max %8.2f us\n", name,
                x["mean_us"].get<double>(), x["p99_us"].get<double>(), x["max_us"].get<double>());
  };
  std::printf("gimbal-fw: %llu ticks, mode %s (%s), aligned %s\n",
              j["ticks"].get<unsigned long long>(), j["mode"].get<std::string>().c_str(),
              j["last_transition"].get<std::string>().c_str(),
              j["aligned"].get<bool>() ? "yes" : "no");
  if (!j["fatal_reason"].get<std::string>().empty()) {
    std::printf("  fatal: %s\n", j["fatal_reason"].get<std::string>().c_str());
  }
  line("wake lateness", t["lateness"]);
  line("inner task", t["inner_exec"]);
  line("estimator task", t["estimator_exec"]);
  std::printf("  overruns %llu, skipped ticks %llu\n", t["overruns"].get<unsigned long long>(),
              t["skipped_ticks"].get<unsigned long long>());
  const auto& e = j["estimator"];
  std::printf("  bias estimate [deg/h] x %.2f y %.2f z %.2f (sigma y %.2f z %.2f)\n",
              e["bias_deg_h"][0].get<double>(), e["bias_deg_h"][1].get<double>(),
              e["bias_deg_h"][2].get<double>(), e["bias_sigma_deg_h"][1].get<double>(),
              e["bias_sigma_deg_h"][2].get<double>());
  std::printf("  INS fused %llu, gated %llu, too old %llu; alignments %llu; INS samples %llu\n",
              e["fused"].get<unsigned long long>(), e["gated"].get<unsigned long long>(),
              e["too_old"].get<unsigned long long>(), e["aligns"].get<unsigned long long>(),
              j["can"]["ins_samples"].get<unsigned long long>());
  const auto& cj = j["can"];
  std::printf(
      "  CAN rx: %.0f frames, rejected %.0f (stale %.0f, future %.0f, counter jumps %.0f), "
      "lost %.0f\n",
      cj["frames_read"].get<double>(), cj["rx_rejected"].get<double>(),
      cj["rx_stale"].get<double>(), cj["rx_future"].get<double>(),
      cj["rx_counter_jumps"].get<double>(), cj["rx_frames_lost"].get<double>());
  // Every health counter that is not zero, on as few lines as fit.
  std::string health;
  for (const auto& [name, value] : j["health"].items()) {
    if (value.get<unsigned long long>() == 0) {
      continue;
    }
    const std::string item = fmt::format("{} {}", name, value.get<unsigned long long>());
    if (!health.empty() && health.size() - health.rfind('\n') + item.size() > 90) {
      health += "\n   ";
    }
    health += " " + item;
  }
  std::printf("  health counters:%s\n", health.empty() ? " all zero" : health.c_str());
  std::printf("  stop: %.1f ms after it was asked for\n", j["stop_latency_s"].get<double>() * 1e3);
  if (j.contains("truth")) {
    std::printf("  true DTG bias [deg/h] y %.2f z %.2f: error y %.2f z %.2f\n",
                j["truth"]["dtg_bias_deg_h"][0].get<double>(),
                j["truth"]["dtg_bias_deg_h"][1].get<double>(),
                j["truth"]["bias_error_deg_h"][0].get<double>(),
                j["truth"]["bias_error_deg_h"][1].get<double>());
  }
}

/// Ticks the firmware until the run's end (the duration on the clock, or a signal); the
/// waiter may end a wait early for the same reasons. exit_ns: the clock when the loop ended.
template <class AfterTick>
int run_loop(fw::Firmware& f, hal::TickWaiter& waiter, hal::MonotonicClock& clock,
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

int finish(const Options& o, const fw::Firmware& f, std::uint64_t ticks, std::uint64_t exit_ns,
           const lockstep::SimBoard* board, capture::FileRecording& rec) {
  const bool recorded = rec.close();
  nlohmann::json j = report(f, ticks, board);
  j["stop_latency_s"] = stop_latency_s(exit_ns);
  if (rec.active()) {
    const capture::RecorderStats c = rec.stats();
    j["capture"] = {{"path", rec.path()},
                    {"written", c.written},
                    {"dropped", c.overflows},
                    {"refused", c.refused},
                    {"clamped", c.clamped},
                    {"max_queued", c.max_queued},
                    {"capacity", fw::RecordQueue::kCapacity}};
  }
  if (!o.quiet) {
    print_report(j);
    if (rec.active()) {
      const auto& c = j["capture"];
      std::printf("  capture %s: %llu frames, %llu dropped (queue full), %llu refused\n",
                  c["path"].get<std::string>().c_str(), c["written"].get<unsigned long long>(),
                  c["dropped"].get<unsigned long long>(), c["refused"].get<unsigned long long>());
    }
  }
  if (!recorded) {
    std::fprintf(stderr, "gimbal-fw: the capture file could not be written in full\n");
  }
  if (!o.stats_json.empty()) {
    std::ofstream out(o.stats_json);
    out << j.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "gimbal-fw: cannot write %s\n", o.stats_json.c_str());
      return 1;
    }
  }
  return 0;
}

/// The run's end: --duration seconds after now on the platform clock (none for 0).
RunEnd run_end(const Options& o, hal::MonotonicClock& clock) {
  RunEnd e;
  if (o.duration_s > 0.0) {
    e.stop_at_ns = clock.now_ns() + static_cast<std::uint64_t>(std::llround(o.duration_s * 1e9));
  }
  return e;
}

int start_firmware(fw::Firmware& f, const fw::FirmwareConfig& c, std::uint64_t min_period_ns) {
  if (auto ok = f.start(c, min_period_ns); !ok) {
    const fw::ConfigProblem& p = f.problem();
    std::fprintf(stderr, "gimbal-fw: start refused: %s%s%s%s%s\n", fw::to_string(ok.error()),
                 *p.field != '\0' ? " (" : "", p.field, *p.field != '\0' ? ": " : "",
                 *p.field != '\0' ? (std::string(p.message) + ")").c_str() : "");
    // A config the firmware refuses is bad input; a device that refused its set-up is not.
    return ok.error() == fw::StartError::kBadConfig ? lx::kExitBadCommandLine : 1;
  }
  return 0;
}

int run_sim(const Options& o, const hostcfg::HostConfig& hc) {
  const bool external = !o.can.empty();
  auto made = lockstep::SimBoard::create(
      hc.sim, external ? lockstep::SimBoard::Can::kExternal : lockstep::SimBoard::Can::kSimulated);
  if (!made) {
    std::fprintf(stderr, "gimbal-fw: %s\n", made.error().c_str());
    return lx::kExitBadCommandLine;  // the scenario's config cannot make a board
  }
  lockstep::SimBoard& board = **made;
  lx::LinuxMonotonicClock clock;
  lx::LinuxTickWaiter linux_waiter;
  std::optional<lx::SocketCanBus> bus;
  if (external) {
    bus.emplace(lx::SocketCanConfig{.interface = o.can});
    if (!bus->open()) {
      std::fprintf(stderr, "gimbal-fw: %s\n", bus->error_message().c_str());
      return 1;
    }
  }
  board.begin_at(clock.now_ns());
  if (external) {
    // The INS comes from elsewhere: the world runs from the agreed epoch (default: now).
    const std::uint64_t epoch =
        o.start_at_unix_s > 0.0 ? lx::monotonic_ns_of_unix_s(o.start_at_unix_s) : clock.now_ns();
    board.start_scenario(epoch);
  }
  lockstep::RealTimeWorldWaiter waiter(linux_waiter, clock, board, {.stop = &g_stop});
  capture::FileRecording rec;
  auto can = rec.open(o.record, external ? o.can : "sim0",
                      external ? static_cast<hal::CanBus&>(*bus) : board.gimbal_can(), clock);
  if (!can) {
    std::fprintf(stderr, "gimbal-fw: %s\n", can.error().c_str());
    return 1;
  }
  rec.comment(fmt::format("gimbal: source=gimbal-fw platform=sim seed={} clock=monotonic_us",
                          hc.sim.scenario.seed));
  if (external) {
    rec.comment(fmt::format("gimbal: scenario_epoch_us={}", board.epoch_ns() / 1000U));
  }
  fw::Firmware f({.dtg_spi = board.dtg_spi(),
                  .encoder_edges = board.encoder_edges(),
                  .can = **can,
                  .torque = board.torque(),
                  .clock = clock});
  fw::FirmwareConfig fc = lockstep::firmware_config_for(hc.sim, board);
  hostcfg::apply_firmware_settings(hc.firmware, fc);
  if (const int rc = start_firmware(f, fc, waiter.min_period_ns()); rc != 0) {
    return rc;
  }
  // A world too slow to reach a deadline wakes the firmware at its stall limit, as a board's
  // timer would, and the scheduler judges the stall (0: the limit is off, and so is this).
  waiter.set_wake_late_ns(fc.fatal_tick_lateness_ns);
  auto faults = lockstep::FaultInjector::create(board, hc.sim.faults, lockstep::busy_stall(clock));
  if (!faults) {  // [faults] (docs/config.md): applied once per tick, from scenario t = 0
    std::fprintf(stderr, "gimbal-fw: %s\n", faults.error().c_str());
    return lx::kExitBadCommandLine;
  }
  const RunEnd end = run_end(o, clock);
  waiter.set_stop_at_ns(end.stop_at_ns);
  if (!o.quiet) {
    std::printf("gimbal-fw: platform sim, CAN %s, inner %u Hz, estimator %u Hz\n",
                external ? o.can.c_str() : "simulated in process", fc.rates.inner_hz,
                fc.rates.estimator_hz);
    std::fflush(stdout);  // a pipe reader (a test, a supervisor) sees the start at once
  }
  app::FirmwareService service;  // systemd: READY=1, WATCHDOG=1 while healthy
  service.ready("sim", fc);
  std::uint64_t ticks = 0;
  std::uint64_t traced = 0;
  std::uint64_t exit_ns = 0;
  const int rc = run_loop(f, waiter, clock, end, ticks, exit_ns, [&] {
    service.after_tick(f, clock);
    if (!board.started() && board.torque().enabled()) {
      board.start_scenario(board.clock().time_ns());
      rec.comment(fmt::format("gimbal: scenario_epoch_us={}", board.epoch_ns() / 1000U));
    }
    if (auto applied = faults->before_next_tick(); !applied) {
      std::fprintf(stderr, "gimbal-fw: %s\n", applied.error().c_str());
      g_stop.store(true);
    }
    if (traced < o.trace_ins && f.counters().ins_samples > traced) {
      traced = f.counters().ins_samples;
      const drivers::can::InsSample& s = f.latest_ins();
      const double epoch = static_cast<double>(board.epoch_ns());
      const double tv = (static_cast<double>(s.validity_time_us) * 1e3 - epoch) * 1e-9;
      const double tr = (static_cast<double>(s.rx_time_us) * 1e3 - epoch) * 1e-9;
      const sim::MotionSample m = board.motion().sample(tv);
      constexpr double kDeg = 1.0 / est::units::kDeg;  // rad -> deg
      std::printf(
          "ins %llu: valid t %.6f s, rx %+.3f ms, board %+.3f ms; roll %.4f (truth %.4f) "
          "pitch %.4f (%.4f) heading %.4f (%.4f) deg\n",
          static_cast<unsigned long long>(traced), tv, (tr - tv) * 1e3,
          (board.scenario_time_s() - tv) * 1e3, s.roll_rad * kDeg, m.roll.angle_rad * kDeg,
          s.pitch_rad * kDeg, m.pitch.angle_rad * kDeg, s.heading_rad * kDeg,
          m.yaw.angle_rad * kDeg);
    }
  });
  service.stopping();
  const int rc2 = finish(o, f, ticks, exit_ns, &board, rec);
  if (rc != 0 || rc2 != 0) {
    return rc != 0 ? rc : rc2;
  }
  if (o.check_bias_error_deg_h > 0.0 || o.check_bias_error_sigmas > 0.0) {
    const est::Vec3 b = f.estimator().ekf().bias_rad_s() / est::units::kDegPerHour;
    const est::Vec3 sigma = f.estimator().ekf().bias_sigma_rad_s() / est::units::kDegPerHour;
    const Eigen::Vector2d bt = board.dtg_bias_rad_s() / est::units::kDegPerHour;
    const double err_y = std::abs(b.y() - bt.x());
    const double err_z = std::abs(b.z() - bt.y());
    const double err = std::max(err_y, err_z);
    // In sigmas: each DTG axis's error over that axis's own 1-sigma (y, z of the m axes).
    const double err_sigmas = std::max(err_y / sigma.y(), err_z / sigma.z());
    bool ok = f.mode() == fw::Mode::kStabilize && f.aligned();
    if (o.check_bias_error_deg_h > 0.0) {
      ok = ok && err <= o.check_bias_error_deg_h;
      std::printf("gimbal-fw: check: mode %s, bias error %.2f deg/h (limit %.2f)\n",
                  fw::to_string(f.mode()), err, o.check_bias_error_deg_h);
    }
    if (o.check_bias_error_sigmas > 0.0) {
      ok = ok && err_sigmas <= o.check_bias_error_sigmas;
      std::printf(
          "gimbal-fw: check: mode %s, bias error %.2f sigmas (y %.2f / %.2f, z %.2f / "
          "%.2f deg/h; limit %g sigmas)\n",
          fw::to_string(f.mode()), err_sigmas, err_y, sigma.y(), err_z, sigma.z(),
          o.check_bias_error_sigmas);
    }
    std::printf("gimbal-fw: check: %s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 3;
  }
  return 0;
}

int run_linux(const Options& o, const hostcfg::HostConfig& hc) {
  const hostcfg::BoardConfig& b = hc.board;
  app::BoardDevices dev(b, o.can);  // opens all four, names every missing one
  if (auto opened = dev.open_all(); !opened) {
    std::fprintf(stderr, "gimbal-fw: %s\n", opened.error().c_str());
    return 1;
  }
  lx::SocketCanBus& bus = dev.can;
  lx::SpidevDevice& spi = dev.spi;
  platform::gpiod::GpiodEdgeSource& gpio = dev.gpio;
  lx::PwmTorqueOutput& pwm = dev.pwm;
  lx::LinuxMonotonicClock clock;
  lx::LinuxTickWaiter waiter;
  capture::FileRecording rec;
  auto can = rec.open(o.record, o.can.empty() ? b.can_interface : o.can, bus, clock);
  if (!can) {
    std::fprintf(stderr, "gimbal-fw: %s\n", can.error().c_str());
    return 1;
  }
  rec.comment("gimbal: source=gimbal-fw platform=linux clock=monotonic_us");
  fw::Firmware f(
      {.dtg_spi = spi, .encoder_edges = gpio, .can = **can, .torque = pwm, .clock = clock});
  const fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(hc);
  if (const int rc = start_firmware(f, fc, waiter.min_period_ns()); rc != 0) {
    return rc;
  }
  const RunEnd end = run_end(o, clock);
  app::FirmwareService service;  // systemd: READY=1, WATCHDOG=1 while healthy
  service.ready("linux", fc);
  std::uint64_t ticks = 0;
  std::uint64_t exit_ns = 0;
  const int rc =
      run_loop(f, waiter, clock, end, ticks, exit_ns, [&] { service.after_tick(f, clock); });
  service.stopping();
  (void)pwm.enable(false);
  const int rc2 = finish(o, f, ticks, exit_ns, nullptr, rec);
  return rc != 0 ? rc : rc2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"gimbal-fw: the gimbal stabilization firmware as a Linux process"};
  app.add_option("--config", o.config_path,
                 "TOML config (scenario, [firmware], [realtime], [board])")
      ->check(CLI::ExistingFile);
  app.add_option("--platform", o.platform, "sim: simulated devices and plant; linux: the board")
      ->check(CLI::IsMember({"sim", "linux"}));
  app.add_option("--can", o.can,
                 "CAN interface (sim: the INS and host bus; linux: overrides [board])");
  app.add_option("--duration", o.duration_s,
                 "seconds of CLOCK_MONOTONIC to run, from the firmware's start (0: until "
                 "SIGINT/SIGTERM); at most a year")
      ->check(lx::finite_in(0.0, kMaxDurationS));
  app.add_option("--start-at", o.start_at_unix_s,
                 "sim with --can: the scenario's t = 0 as a Unix time (as given to gimbal-sim)")
      ->check(lx::finite_positive());
  app.add_flag("--print-config", o.print_config, "print the effective config and exit");
  app.add_flag("--quiet", o.quiet, "no report on stdout");
  app.add_option("--stats-json", o.stats_json, "write the end-of-run report as JSON");
  app.add_option("--check-bias-error-deg-h", o.check_bias_error_deg_h,
                 "sim: exit 3 unless the run ends aligned in STABILIZE with the DTG bias "
                 "estimate within this of the truth")
      ->check(lx::finite_positive());
  app.add_option("--check-bias-error-sigmas", o.check_bias_error_sigmas,
                 "sim: exit 3 unless the run ends aligned in STABILIZE with each DTG axis's bias "
                 "error within this many of the filter's own sigmas (with the option above: both)")
      ->check(lx::finite_positive());
  app.add_option("--record", o.record,
                 "write every CAN frame sent and received to this capture file (candump -l "
                 "format; docs/protocols/capture.md)");
  app.add_option("--trace-ins", o.trace_ins,
                 "sim: print the first N INS samples against the simulated truth")
      ->check(lx::decimal_in(0, 1'000'000));
  if (const auto rc = lx::parse_command_line(app, argc, argv)) {
    return *rc;
  }
  if (o.platform == "linux" &&
      (o.check_bias_error_deg_h > 0.0 || o.check_bias_error_sigmas > 0.0 || o.trace_ins > 0)) {
    std::fprintf(stderr,
                 "gimbal-fw: --check-* and --trace-ins need the simulated truth "
                 "(--platform sim)\n");
    return lx::kExitBadCommandLine;
  }
  if (o.start_at_unix_s > 0.0 && (o.platform != "sim" || o.can.empty())) {
    std::fprintf(stderr,
                 "gimbal-fw: --start-at is the scenario's epoch for --platform sim with "
                 "--can: without them nothing uses it\n");
    return lx::kExitBadCommandLine;
  }
  if (o.start_at_unix_s > 0.0 && lx::monotonic_ns_of_unix_s(o.start_at_unix_s) == 0) {
    std::fprintf(stderr,
                 "gimbal-fw: --start-at %.3f has no CLOCK_MONOTONIC time here (before this "
                 "machine booted, or too far ahead)\n",
                 o.start_at_unix_s);
    return lx::kExitBadCommandLine;
  }

  std::expected<hostcfg::HostConfig, std::string> hc =
      o.config_path.empty() ? hostcfg::default_host_config()
                            : hostcfg::load_host_config_file(o.config_path);
  if (!hc) {
    std::fprintf(stderr, "gimbal-fw: %s\n", hc.error().c_str());
    return 2;
  }
  if (o.print_config) {
    std::printf("%s\n%s", sim::to_toml(hc->sim).c_str(),
                hostcfg::host_sections_to_toml(*hc).c_str());
    return 0;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto rt = lx::apply_realtime(hc->realtime);
  if (!rt) {
    std::fprintf(stderr, "gimbal-fw: realtime: %s\n", rt.error().message.c_str());
    return 2;
  }
  for (const std::string& w : rt->warnings) {
    std::fprintf(stderr, "gimbal-fw: warning: %s\n", w.c_str());
  }
  if (!o.quiet) {
    std::printf("gimbal-fw: real-time set-up: %s\n", rt->summary().c_str());
  }
  return o.platform == "sim" ? run_sim(o, *hc) : run_linux(o, *hc);
}
