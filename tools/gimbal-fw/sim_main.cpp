// gimbal-fw-sim: the firmware on the simulated platform (docs/firmware/app.md, "gimbal-fw").
//
// The simulated DTG, encoders, amplifiers and plant run in this process (platform/sim's
// lock-step SimBoard), in real time on CLOCK_MONOTONIC; the INS and the host are on the CAN
// interface given by --can (e.g. vcan0: gimbal-sim --can vcan0 sends the scenario's INS), or,
// without --can, on a simulated wire in process with the scenario's INS model. The firmware,
// the scheduler, the real-time set-up and the command line are gimbal-fw's; --check-* and
// --trace-ins compare the estimate with the simulated truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <optional>

#include "fw_program.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/lockstep/fault_injector.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/lockstep/real_time_world_waiter.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "gimbal/platform/linux/tick_waiter.hpp"
#include "gimbal/platform/linux/wall_clock.hpp"
#include "gimbal/scenario/config.hpp"
#include "service.hpp"

namespace gimbal::app {
namespace {

namespace lx = platform::linux_os;

int run_sim(const Options& o, const hostcfg::HostConfig& hc, const sim::SimConfig& world) {
  const bool external = !o.can.empty();
  auto made =
      sim::lockstep::SimBoard::create(world, external ? sim::lockstep::SimBoard::Can::kExternal
                                                      : sim::lockstep::SimBoard::Can::kSimulated);
  if (!made) {
    std::fprintf(stderr, "gimbal-fw: %s\n", made.error().c_str());
    return lx::kExitBadCommandLine;  // the scenario's config cannot make a board
  }
  sim::lockstep::SimBoard& board = **made;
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
  sim::lockstep::RealTimeWorldWaiter waiter(linux_waiter, clock, board, {.stop = stop_flag()});
  capture::FileRecording rec;
  auto can = rec.open(o.record, external ? o.can : "sim0",
                      external ? static_cast<hal::CanBus&>(*bus) : board.gimbal_can(), clock);
  if (!can) {
    std::fprintf(stderr, "gimbal-fw: %s\n", can.error().c_str());
    return 1;
  }
  rec.comment(fmt::format("gimbal: source=gimbal-fw platform=sim seed={} clock=monotonic_us",
                          world.scenario.seed));
  if (external) {
    rec.comment(
        fmt::format("gimbal: scenario_epoch_us={}", board.epoch_ns() / est::units::kNsPerUs));
  }
  std::optional<lx::FileSlots> store = open_param_store(o);
  std::optional<lx::FileSlots> bias_store = open_bias_store(o);
  lx::RealtimeWallClock wall_clock;
  fw::Firmware f({.dtg_spi = board.dtg_spi(),
                  .encoder_edges = board.encoder_edges(),
                  .can = **can,
                  .torque = board.torque(),
                  .clock = clock,
                  .store = store ? &*store : nullptr,
                  .bias_store = bias_store ? &*bias_store : nullptr,
                  .wall_clock = &wall_clock,
                  .store_writer = true});
  fw::FirmwareConfig fc = sim::lockstep::firmware_config_for(world, board);
  hostcfg::apply_firmware_section(hc.firmware, fc);
  if (const int rc = start_firmware(f, fc, waiter.min_period_ns()); rc != 0) {
    return rc;
  }
  // A world too slow to reach a deadline wakes the firmware at its stall limit, as a board's
  // timer would, and the scheduler judges the stall (0: the limit is off, and so is this).
  // The running config's: a saved fatal_tick_lateness_ms (a restart key) is in it, fc is the
  // file's.
  waiter.set_wake_late_ns(f.config().fatal_tick_lateness_ns);
  auto faults =
      sim::lockstep::FaultInjector::create(board, world.faults, sim::lockstep::busy_stall(clock));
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
  StoreWriter writer(f);
  const int rc = run_loop(f, waiter, clock, end, ticks, exit_ns, [&] {
    service.after_tick(f, clock);
    if (!board.started() && board.torque().enabled()) {
      board.start_scenario(board.clock().time_ns());
      rec.comment(
          fmt::format("gimbal: scenario_epoch_us={}", board.epoch_ns() / est::units::kNsPerUs));
    }
    if (auto applied = faults->before_next_tick(); !applied) {
      std::fprintf(stderr, "gimbal-fw: %s\n", applied.error().c_str());
      stop();
    }
    if (traced < o.trace_ins && f.counters().ins_samples > traced) {
      traced = f.counters().ins_samples;
      const drivers::can::InsSample& s = f.latest_ins();
      const double epoch = static_cast<double>(board.epoch_ns());
      const double tv = (static_cast<double>(s.validity_time_us * est::units::kNsPerUs) - epoch) *
                        est::units::kSPerNs;
      const double tr =
          (static_cast<double>(s.rx_time_us * est::units::kNsPerUs) - epoch) * est::units::kSPerNs;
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
  writer.stop();
  const est::Vec3 b_hat = f.estimator().ekf().bias_rad_s() / est::units::kDegPerHour;
  const Eigen::Vector2d b_true = board.dtg_bias_rad_s() / est::units::kDegPerHour;
  const nlohmann::json truth = {
      {"dtg_bias_deg_h", {b_true.x(), b_true.y()}},
      {"bias_error_deg_h", {b_hat.y() - b_true.x(), b_hat.z() - b_true.y()}},
      {"scenario_time_s", board.scenario_time_s()}};
  save_bias_at_end(o, f);
  const int rc_save = save_params_at_end(o, f);
  const int rc2 = finish(o, f, ticks, exit_ns, rec, truth);
  if (rc != 0 || rc2 != 0 || rc_save != 0) {
    return rc != 0 ? rc : (rc2 != 0 ? rc2 : rc_save);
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

class SimPlatform final : public Platform {
 public:
  [[nodiscard]] const char* name() const override { return "sim"; }
  [[nodiscard]] const char* program() const override { return "gimbal-fw-sim"; }
  [[nodiscard]] const char* other_program() const override { return "gimbal-fw"; }
  /// The simulated world's sections of the same file (gimbal-sim's reader; it leaves the host
  /// sections to the host config's, as that one leaves these).
  [[nodiscard]] std::expected<void, std::string> load(const Options& o) override {
    auto world = sim::load_config_files(o.config_paths);
    if (!world) {
      return std::unexpected(world.error());
    }
    world_ = std::move(*world);
    return {};
  }
  [[nodiscard]] std::string config_toml(const hostcfg::HostConfig& /*hc*/) const override {
    return sim::to_toml(world_);
  }
  [[nodiscard]] int run(const Options& o, const hostcfg::HostConfig& hc) override {
    return run_sim(o, hc, world_);
  }

 private:
  sim::SimConfig world_;
};

}  // namespace
}  // namespace gimbal::app

int main(int argc, char** argv) {
  gimbal::app::SimPlatform p;
  return gimbal::app::run_program(argc, argv, p);
}
