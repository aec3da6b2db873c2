// The encoder decoder's cost: one quadrature edge through QuadratureChannel, and one driver
// poll draining 64 edges from an in-memory source (the per-poll overhead on top).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

#include "gimbal/drivers/encoder/encoder_driver.hpp"
#include "gimbal/drivers/encoder/quadrature_channel.hpp"

namespace {

using gimbal::drivers::encoder::EncoderConfig;
using gimbal::drivers::encoder::LineEdge;
using gimbal::drivers::encoder::LineRole;
using gimbal::drivers::encoder::QuadratureChannel;

// Forward cycle 00 -> 10 -> 11 -> 01 -> 00: A rise, B rise, A fall, B fall.
constexpr std::array<LineEdge, 4> kCycle = {
    LineEdge{0, LineRole::kA, true}, LineEdge{0, LineRole::kB, true},
    LineEdge{0, LineRole::kA, false}, LineEdge{0, LineRole::kB, false}};

void BM_QuadratureEdge(benchmark::State& state) {
  QuadratureChannel ch{EncoderConfig{}};
  ch.start(0);
  std::uint64_t t = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    LineEdge e = kCycle[k];
    e.time_ns = (t += 12'500);  // 80k edges/s: 2 rev/s at 10000 lines
    ch.on_edge(e);
    k = (k + 1) & 3U;
  }
  benchmark::DoNotOptimize(ch.position_counts());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QuadratureEdge);

// An edge source that hands out the base encoder's next 64 edges on every read.
class CycleSource final : public gimbal::hal::GpioEdgeSource {
 public:
  std::uint64_t t_ns = 0;
  std::size_t k = 0;
  std::size_t left = 0;

 private:
  gimbal::Result<std::size_t, gimbal::hal::Error> DoReadEvents(
      std::span<gimbal::hal::EdgeEvent> out) override {
    std::size_t n = 0;
    for (; n < out.size() && left > 0; ++n, --left) {
      const LineEdge& c = kCycle[k];
      out[n] = gimbal::hal::EdgeEvent{
          t_ns += 6'250, c.role == LineRole::kA ? std::uint8_t{0} : std::uint8_t{1},
          c.level ? gimbal::hal::Edge::kRising : gimbal::hal::Edge::kFalling};
      k = (k + 1) & 3U;
    }
    return n;
  }
  gimbal::Result<bool, gimbal::hal::Error> DoReadLine(std::uint8_t) override { return false; }
  [[nodiscard]] std::uint8_t DoLineCount() const override { return 9; }
  [[nodiscard]] std::uint64_t DoOverflows() const override { return 0; }
};

void BM_DriverPoll64Edges(benchmark::State& state) {
  CycleSource src;
  gimbal::drivers::encoder::EncoderDriverConfig cfg;
  cfg.encoders[0].max_speed_rad_s = 30.0;  // 64 edges per 400 us poll stay below a storm
  gimbal::drivers::encoder::EncoderDriver driver(src, cfg);
  if (!driver.init(0)) {
    state.SkipWithError("init failed");
    return;
  }
  for (auto _ : state) {
    src.left = 64;
    benchmark::DoNotOptimize(driver.poll(src.t_ns + 1'000));
  }
  benchmark::DoNotOptimize(driver.reading(gimbal::drivers::encoder::Joint::kBase).count);
  state.SetItemsProcessed(state.iterations() * 64);
}
BENCHMARK(BM_DriverPoll64Edges);

}  // namespace

BENCHMARK_MAIN();
