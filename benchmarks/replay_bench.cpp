// gimbal-replay's speed on a 10-minute capture.
// The capture is the paper scenario, 600 s, seed 1, recorded through the firmware in lock-step
// as gimbal-sim --record makes it (made once at start-up, in memory: about 2 million lines,
// 98 MB). Each iteration is what `gimbal-replay estimator` / `motion` does with a file: read and
// classify every line, decode every frame, run the estimator (or build the motion track and run
// the closed loop twice, filter on and off). docs/performance.md has the figures.
//
// The *Stream* cases are the streaming replay gimbal-replay runs (docs/tools/replay.md,
// "Streaming"): two passes over the text (std::ispanstream: read in place, not copied), no frame
// kept, the states handed to a sink that drops them. heap_peak_MB is the most heap in use
// beyond what was in use before, sampled at every estimator step (glibc's mallinfo2, mmapped blocks
// included), for the in-memory replay too: the memory that grows with the capture.
// BM_EstimatorReplayStreamFile replays the capture file named by GIMBAL_REPLAY_BENCH_CAPTURE (a
// 1-hour one: not made here, it takes 30 s and 354 MB) as gimbal-replay does, from the file, twice.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <malloc.h>
#include <memory>
#include <span>
#include <spanstream>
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

std::int64_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<std::int64_t>(m.uordblks + m.hblkhd);  // small blocks and mmapped ones
}

fw::FirmwareConfig firmware_config() {
  fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(hostcfg::default_host_config());
  fw::apply_derived(fc);
  return fc;
}

std::ispanstream view(const std::string& text) {
  return std::ispanstream(std::span<const char>(text.data(), text.size()));
}

const std::string& ten_minute_capture() {
  static const std::string text = [] {
    sim::SimConfig config = sim::default_config();
    config.scenario.duration_s = kCaptureS;
    auto queue = std::make_unique<fw::RecordQueue>();
    std::ostringstream out;
    capture::CaptureRecorder recorder(out, "can0", *queue);
    recorder.comment("gimbal: source=bench_replay scenario_epoch_us=0");
    sim::lockstep::CanRecording rec;
    rec.queue = queue.get();
    rec.after_tick = [&](const sim::lockstep::SimBoard&) { (void)recorder.drain(); };
    if (!sim::lockstep::run_closed_loop_through_firmware(config, {}, {}, {}, rec)) {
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
    std::ispanstream in = view(text);
    replay::LoadedCapture c = replay::load_capture(in);
    benchmark::DoNotOptimize(c.frames.data());
  }
  state.counters["lines"] = static_cast<double>(std::count(text.begin(), text.end(), '\n'));
  state.counters["MB"] = static_cast<double>(text.size()) * 1e-6;
}
BENCHMARK(BM_LoadCapture)->Unit(benchmark::kMillisecond)->Iterations(3);

/// Pass 1 of the streaming replay alone: read and classify every line, find the clock.
void BM_ScanCapture(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  for (auto _ : state) {
    std::ispanstream in = view(text);
    replay::CaptureScan scan = replay::scan_capture(in);
    benchmark::DoNotOptimize(scan.report.data_frames);
  }
}
BENCHMARK(BM_ScanCapture)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_EstimatorReplay10Min(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  const fw::FirmwareConfig fc = firmware_config();
  std::uint64_t steps = 0;
  std::int64_t peak = 0;
  for (auto _ : state) {
    const std::int64_t before = heap_in_use();
    std::ispanstream in = view(text);
    replay::LoadedCapture c = replay::load_capture(in);
    auto r = replay::replay_estimator(c, fc);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    peak = std::max(peak, heap_in_use() - before);  // the frames and every state, held
    steps = r->steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["capture_s"] = kCaptureS;
  state.counters["heap_peak_MB"] = static_cast<double>(peak) * 1e-6;
}
BENCHMARK(BM_EstimatorReplay10Min)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The streaming estimator replay of `open()`'s capture (called twice: pass 1, pass 2).
template <class Open>
void stream_estimator(benchmark::State& state, const Open& open, double capture_s) {
  const fw::FirmwareConfig fc = firmware_config();
  std::uint64_t steps = 0;
  std::int64_t peak = 0;
  for (auto _ : state) {
    const std::int64_t before = heap_in_use();
    auto in1 = open();
    replay::CaptureScan scan = replay::scan_capture(*in1);
    auto in2 = open();
    auto r = replay::replay_estimator_stream(
        *in2, scan, fc,
        {.state =
             [&](const replay::StateRecord&) { peak = std::max(peak, heap_in_use() - before); },
         .recorded = {}});
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    steps = r->steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  if (capture_s > 0.0) {
    state.counters["capture_s"] = capture_s;
  }
  state.counters["heap_peak_MB"] = static_cast<double>(peak) * 1e-6;
}

void BM_EstimatorReplayStream10Min(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  stream_estimator(
      state, [&] { return std::make_unique<std::ispanstream>(view(text)); }, kCaptureS);
}
BENCHMARK(BM_EstimatorReplayStream10Min)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_EstimatorReplayStreamFile(benchmark::State& state) {
  const char* path = std::getenv("GIMBAL_REPLAY_BENCH_CAPTURE");
  if (path == nullptr || !std::ifstream(path)) {
    state.SkipWithError("GIMBAL_REPLAY_BENCH_CAPTURE names no capture file (docs/performance.md)");
    return;
  }
  const std::string file(path);
  stream_estimator(
      state, [&] { return std::make_unique<std::ifstream>(file, std::ios::binary); }, 0.0);
}
BENCHMARK(BM_EstimatorReplayStreamFile)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_MotionReplay10Min(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  for (auto _ : state) {
    std::ispanstream in = view(text);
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

/// gimbal-replay motion's way: two passes, only the INS samples kept (the track needs them).
void BM_MotionReplayStream10Min(benchmark::State& state) {
  const std::string& text = ten_minute_capture();
  for (auto _ : state) {
    std::ispanstream in1 = view(text);
    const replay::CaptureScan scan = replay::scan_capture(in1);
    std::ispanstream in2 = view(text);
    auto r = replay::replay_motion(replay::motion_input(in2, scan), sim::default_config(), 0.0);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->filter_on.summary.los_drift_total_deg);
  }
  state.counters["capture_s"] = kCaptureS;
}
BENCHMARK(BM_MotionReplayStream10Min)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
