// DTG SPI frame: CRC, frame check + decode, and one DtgDriver::poll() in run (driver work
// plus a minimal in-memory device that encodes one frame per transfer).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/dtg/dtg_frame.hpp"

namespace {

namespace dtg = gimbal::drivers::dtg;
using Bytes = std::array<std::uint8_t, dtg::kFrameBytes>;

Bytes worked_frame() {
  dtg::DataFrame f;
  f.status = dtg::status::kMarker | dtg::status::kRunning | dtg::status::kDataValid;
  f.counter = 0xFFFF;
  f.dtheta_y_lsb = 1234567;
  f.dtheta_z_lsb = -7654321;
  f.temperature_lsb = 3264;
  Bytes b{};
  dtg::encode_data_frame(f, b);
  return b;
}

void BM_DtgCrc16_18Bytes(benchmark::State& state) {
  const Bytes b = worked_frame();
  for (auto _ : state) {
    benchmark::DoNotOptimize(dtg::crc16(std::span(b).first<dtg::kDataCrcOffset>()));
  }
}
BENCHMARK(BM_DtgCrc16_18Bytes);

void BM_DtgCheckAndDecodeFrame(benchmark::State& state) {
  Bytes b = worked_frame();
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.data());
    const dtg::FrameCheck c = dtg::check_data_frame(b);
    const dtg::DataFrame f = dtg::decode_data_frame(b);
    benchmark::DoNotOptimize(c);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_DtgCheckAndDecodeFrame);

// Answers every command as the spec says, always running with a valid, new sample.
class EchoDevice final : public gimbal::hal::SpiDevice {
  gimbal::hal::Status DoConfigure(const gimbal::hal::SpiConfig&) override { return {}; }
  gimbal::hal::Status DoTransfer(std::span<const std::uint8_t> tx,
                                 std::span<std::uint8_t> rx) override {
    dtg::DataFrame f = reply_;
    f.status = dtg::status::kMarker | dtg::status::kRunning | dtg::status::kDataValid;
    f.counter = ++counter_;
    f.dtheta_y_lsb = 1000;
    f.dtheta_z_lsb = -1000;
    dtg::encode_data_frame(f, rx.first<dtg::kFrameBytes>());
    const dtg::Command c = dtg::decode_command(tx.first<dtg::kFrameBytes>()).command;
    regs_[c.reg & 3U] = c.cmd == dtg::Cmd::kWriteReg ? c.value : regs_[c.reg & 3U];
    reply_.reply_cmd = static_cast<std::uint8_t>(c.cmd);
    reply_.reply_reg = c.reg;
    reply_.reply_value = c.cmd == dtg::Cmd::kNop ? 0 : regs_[c.reg & 3U];
    return {};
  }
  dtg::DataFrame reply_{};
  std::array<std::uint16_t, 4> regs_ = {dtg::kWhoAmIValue, 1, 0, 0};
  std::uint16_t counter_ = 0;
};

void BM_DtgDriverPollInRun(benchmark::State& state) {
  EchoDevice dev;
  dtg::DtgDriver driver(dev, dtg::DtgDriverConfig{});
  std::uint64_t t = 0;
  for (int i = 0; i < 100 && !driver.running(); ++i) {
    t += 500'000;
    benchmark::DoNotOptimize(driver.poll(t));
  }
  if (!driver.running()) {
    state.SkipWithError("driver did not reach run");
    return;
  }
  for (auto _ : state) {
    t += 500'000;
    benchmark::DoNotOptimize(driver.poll(t));
  }
  if (driver.health().good_samples < state.iterations()) {
    state.SkipWithError("samples were rejected");
  }
}
BENCHMARK(BM_DtgDriverPollInRun);

}  // namespace

BENCHMARK_MAIN();
