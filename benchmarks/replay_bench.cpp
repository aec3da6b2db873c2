// gimbal-replay's speed on a 10-minute capture.
// The capture is the paper scenario, 600 s, seed 1, recorded through the firmware in lock-step
// as gimbal-sim --record makes it (made once at start-up, in memory: about 2 million lines,
// 98 MB). Each iteration is what `gimbal-replay estimator` / `motion` does with a file: read and
// classify every line, decode every frame, run the estimator (or build the motion track and run
// the closed loop twice, filter on and off). docs/performance.md has the figures.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

#include "gimbal/capture/recorder.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "gimbal/replay/motion_replay.hpp"

namespace {

using namespace gimbal;  // NOLINT(google-build-using-namespace): a benchmark file

constexpr double kCaptureS = 600.0;

const std::string& ten_minute_capture() {
  static const std::string text = [] {
    sim::SimConfig config = sim::default_config();
    config.scenario.duration_s = kCaptureS;
    auto queue = std::make_unique<fw::RecordQueue>();
    std::ostringstream out;
    capture::CaptureRecorder recorder(out, "can0", *queue);
    recorder.comment("gimbal: source=bench_replay scenario_epoch_us=0");
    lockstep::CanRecording rec;
    rec.queue = queue.get();
    rec.after_tick = [&](const lockstep::SimBoard&) { (void)recorder.drain(); };
    if (!lockstep::run_closed_loop_through_firmware(config, {}, {}, {}, rec)) {
      std::abort();
    }
    recorder.stop();
    return out.str();
  }();
  return text;
}

void BM_LoadCapture(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  for (auto _ : state) {
    std::istringstream in(text);
    replay::LoadedCapture c = replay::load_capture(in);
    benchmark::DoNotOptimize(c.frames.data());
  }
  state.counters["lines"] = static_cast<double>(std::count(text.begin(), text.end(), '\n'));
  state.counters["MB"] = static_cast<double>(text.size()) * 1e-6;
}
BENCHMARK(BM_LoadCapture)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_EstimatorReplay10Min(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(hostcfg::default_host_config());
  fw::apply_derived(fc);
  std::uint64_t steps = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    replay::LoadedCapture c = replay::load_capture(in);
    auto r = replay::replay_estimator(c, fc);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    steps = r->steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["capture_s"] = kCaptureS;
}
BENCHMARK(BM_EstimatorReplay10Min)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MotionReplay10Min(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  for (auto _ : state) {
    std::istringstream in(text);
    replay::LoadedCapture c = replay::load_capture(in);
    auto r = replay::replay_motion(c, sim::default_config(), 0.0);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->filter_on.summary.los_drift_total_deg);
  }
  state.counters["capture_s"] = kCaptureS;
}
BENCHMARK(BM_MotionReplay10Min)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
