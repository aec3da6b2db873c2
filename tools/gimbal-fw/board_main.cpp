// gimbal-fw: the firmware on the board (docs/firmware/app.md, "gimbal-fw"; docs/board.md).
//
// The board's devices come from the config's [board] section: SocketCAN (the INS and the
// host), spidev (the DTG), libgpiod edges (the encoders), PWM (the amplifiers); a device that
// is missing stops the start with its name. The firmware runs on the scheduler with absolute
// clock_nanosleep on CLOCK_MONOTONIC and the real-time set-up of [realtime]. This binary, the
// one packaged for the board, links no simulator: gimbal-fw-sim runs the same firmware on the
// simulated platform, with the same command line.
#include <cstdio>
#include <optional>

#include "board_devices.hpp"
#include "fw_program.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/tick_waiter.hpp"
#include "gimbal/platform/linux/wall_clock.hpp"
#include "service.hpp"

namespace gimbal::app {
namespace {

namespace lx = platform::linux_os;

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
  std::optional<lx::FileSlots> store = open_param_store(o);
  std::optional<lx::FileSlots> bias_store = open_bias_store(o);
  lx::RealtimeWallClock wall_clock;
  fw::Firmware f({.dtg_spi = spi,
                  .encoder_edges = gpio,
                  .can = **can,
                  .torque = pwm,
                  .clock = clock,
                  .store = store ? &*store : nullptr,
                  .bias_store = bias_store ? &*bias_store : nullptr,
                  .wall_clock = &wall_clock,
                  .store_writer = true});
  const fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(hc);
  if (const int rc = start_firmware(f, fc, waiter.min_period_ns()); rc != 0) {
    return rc;
  }
  const RunEnd end = run_end(o, clock);
  app::FirmwareService service;  // systemd: READY=1, WATCHDOG=1 while healthy
  service.ready("linux", fc);
  std::uint64_t ticks = 0;
  std::uint64_t exit_ns = 0;
  StoreWriter writer(f);
  const int rc =
      run_loop(f, waiter, clock, end, ticks, exit_ns, [&] { service.after_tick(f, clock); });
  service.stopping();
  writer.stop();
  (void)pwm.enable(false);
  save_bias_at_end(o, f);
  const int rc_save = save_params_at_end(o, f);
  const int rc2 = finish(o, f, ticks, exit_ns, rec, std::nullopt);
  return rc != 0 ? rc : (rc2 != 0 ? rc2 : rc_save);
}

class BoardPlatform final : public Platform {
 public:
  [[nodiscard]] const char* name() const override { return "linux"; }
  [[nodiscard]] const char* program() const override { return "gimbal-fw"; }
  [[nodiscard]] const char* other_program() const override { return "gimbal-fw-sim"; }
  [[nodiscard]] int run(const Options& o, const hostcfg::HostConfig& hc) override {
    return run_linux(o, hc);
  }
};

}  // namespace
}  // namespace gimbal::app

int main(int argc, char** argv) {
  gimbal::app::BoardPlatform p;
  return gimbal::app::run_program(argc, argv, p);
}
