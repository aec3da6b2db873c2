// Execution time of the firmware's tasks on the running firmware: the
// paper scenario through fw::Firmware on the simulated board (lockstep::SimBoard), in lock-step
// through sim::SimTickWaiter, in STABILIZE, as tests/firmware/app/firmware_fixture.hpp
// runs it.
//
// In lock-step the simulated clock does not move while a task runs, so the scheduler's own
// statistics would read 0. Scheduler::run_once is therefore given a measurement clock: the
// simulated time plus the real time elapsed since the waiter last woke (WakeStampWaiter wraps
// the SimTickWaiter and stamps the instant after the world advanced). Task times are real; every
// time stays within microseconds of the simulated deadline, so a tick overruns only when it
// really took longer than a period (below). The firmware itself keeps the simulated clock.
//
// Per repetition: a fresh board and firmware, boot to STABILIZE (not measured), reset_stats(),
// then kTicks ticks (120 s of scenario at 2 kHz; a 50-ms sleep between two ticks every 20 s
// of scenario, outside every measured window, for SCHED_FIFO runs). The counters are the
// scheduler's TimingStats per task (percentile_ns takes percent; 100-ns buckets, the max
// exact) and the whole tick (all due tasks, exact percentiles from every sample).
//
// Variants (the argument):
//   0 nominal   the paper scenario
//   1 flood     the gimbal's CAN receive queue kept full of command frames with bad CRCs from
//               the host node, refilled after every tick (outside the measured window); a few
//               slots are left so that the INS frames still get in
//   2 latency   20 ms of INS latency (the estimator replays 5 steps per fusion)
//   3 params    1 000 GMB_ParamReq per second from the host (one every second tick), cycling
//               Get, Describe, SetLow, SetHigh with commit of a live gain (50 / 51 Hz): 250
//               live retunes per second, the loop's worst parameter traffic (issue 16)
// Times are wall time (std::chrono::steady_clock): host stalls are included. A stall longer
// than a period is a real overrun of that tick (counted in `overruns`, the grid then skips as
// on the board); `false_overruns` (an overrun in a tick that took less than a period, i.e. a
// wrong measurement clock) fails the benchmark. Allocations are counted (operator new) inside
// the scheduler's tick after the world advanced (the firmware) and in the world's advance (the
// simulated board, host code).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <expected>
#include <memory>
#include <new>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/firmware/params/param_table.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "gimbal/platform/sim/sim_tick_waiter.hpp"

// ---- allocation counter (whole process; read around the measured run) ----------------------

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

// GCC sees the replaced new and delete inlined into each other and warns about malloc/free.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

namespace can = gimbal::drivers::can;
namespace fw = gimbal::fw;
namespace hal = gimbal::hal;
namespace lockstep = gimbal::sim::lockstep;
namespace psim = gimbal::sim;

constexpr std::uint64_t kTicks = 240'000;  // 120 s at 2 kHz
constexpr std::uint64_t kMaxWarmupTicks = 20'000;
constexpr std::uint64_t kTicksPerBlock = 40'000;  // 20 s of scenario, then a short sleep
constexpr std::chrono::milliseconds kBlockPause{50};
constexpr std::size_t kFloodFreeSlots = 8;  // left free in the gimbal's rx queue for the INS

enum class Variant : int { kNominal = 0, kFlood = 1, kLatency = 2, kParams = 3 };

std::uint64_t real_now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

/// The SimTickWaiter, plus the real instant at which it returned (after the world advanced).
class WakeStampWaiter final : public hal::TickWaiter {
 public:
  explicit WakeStampWaiter(psim::SimTickWaiter& inner) : inner_(inner) {}
  [[nodiscard]] std::uint64_t woke_real_ns() const { return woke_real_ns_; }
  /// The process's allocation count right after the world advanced (the tick's tasks follow).
  [[nodiscard]] std::uint64_t allocations_at_wake() const { return allocations_at_wake_; }
  /// Allocations made while the world advanced (the board: host code), since construction.
  [[nodiscard]] std::uint64_t world_allocations() const { return world_allocations_; }

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override {
    const std::uint64_t before = g_allocations.load(std::memory_order_relaxed);
    auto woke = inner_.wait_until(deadline_ns);
    world_allocations_ += g_allocations.load(std::memory_order_relaxed) - before;
    allocations_at_wake_ = g_allocations.load(std::memory_order_relaxed);
    woke_real_ns_ = real_now_ns();
    return woke;
  }
  [[nodiscard]] std::uint64_t DoMinPeriodNs() const override { return inner_.min_period_ns(); }

  psim::SimTickWaiter& inner_;
  std::uint64_t woke_real_ns_ = 0;
  std::uint64_t allocations_at_wake_ = 0;
  std::uint64_t world_allocations_ = 0;
};

/// Simulated time + the real time since the waiter woke. Also remembers the first and the last
/// read of the tick (the whole tick's time).
class MeasurementClock final : public hal::MonotonicClock {
 public:
  MeasurementClock(psim::SimClock& sim, const WakeStampWaiter& waiter)
      : sim_(sim), waiter_(waiter) {}
  [[nodiscard]] std::uint64_t first_ns() const { return first_ns_; }
  [[nodiscard]] std::uint64_t last_ns() const { return last_ns_; }
  void new_tick() { fresh_ = true; }

 private:
  std::uint64_t DoNowNs() override {
    const std::uint64_t real = real_now_ns();
    const std::uint64_t since = real > waiter_.woke_real_ns() ? real - waiter_.woke_real_ns() : 0;
    std::uint64_t t = sim_.time_ns() + since;
    if (t < last_ns_) {  // monotonic across ticks whatever the real clock did
      t = last_ns_;
    }
    if (fresh_) {
      first_ns_ = t;
      fresh_ = false;
    }
    last_ns_ = t;
    return t;
  }

  psim::SimClock& sim_;
  const WakeStampWaiter& waiter_;
  bool fresh_ = true;
  std::uint64_t first_ns_ = 0;
  std::uint64_t last_ns_ = 0;
};

/// Exact percentile (p in percent) of samples, nearest rank; sorts the vector.
double exact_percentile(std::vector<std::uint32_t>& v, double p) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  rank = std::clamp<std::size_t>(rank, 1, v.size());
  return static_cast<double>(v[rank - 1]);
}

void report_stats(benchmark::State& state, const std::string& name, const fw::TimingStats& s) {
  state.counters[name + "_p50_ns"] = static_cast<double>(s.percentile_ns(50));
  state.counters[name + "_p99_ns"] = static_cast<double>(s.percentile_ns(99));
  state.counters[name + "_p99.9_ns"] = static_cast<double>(s.percentile_ns(99.9));
  state.counters[name + "_max_ns"] = static_cast<double>(s.max_ns);
  state.counters[name + "_mean_ns"] = s.mean_ns();
  state.counters[name + "_runs"] = static_cast<double>(s.count);
  state.counters[name + "_over_25.6us"] = static_cast<double>(s.overflow);
  std::uint64_t over_5us = s.overflow;  // runs of 5 us or more (buckets from 5 us, overflow)
  for (std::size_t i = 5000 / s.bucket_width_ns; i < s.histogram.size(); ++i) {
    over_5us += s.histogram[i];
  }
  state.counters[name + "_over_5us"] = static_cast<double>(over_5us);
}

/// The k-th request of the params variant (k counts the requests sent).
can::ParamReq param_traffic(std::uint64_t k, std::uint16_t id) {
  const double value = (k / 4) % 2 == 0 ? 50.0 : 51.0;
  const auto set = can::param_set_requests(id, value, true);
  switch (k % 4) {
    case 0:
      return can::param_request(can::ParamOp::kGet, id);
    case 1:
      return can::param_request(can::ParamOp::kDescribe, id,
                                static_cast<std::uint32_t>((k / 4) % 16));
    case 2:
      return set[0];
    default:
      return set[1];
  }
}

/// Keeps the gimbal's receive queue full (all but kFloodFreeSlots) of command frames with bad
/// CRCs, delivered at once so that the wire's in-flight list stays short.
void refill_flood(lockstep::SimBoard& board, can::HostTransmitter& tx) {
  auto& gimbal = board.gimbal_can();
  const std::size_t target = gimbal::sim::can::SimCanNode::kMaxRxQueue - kFloodFreeSlots;
  std::size_t n = 0;
  while (gimbal.rx_pending() + n < target) {
    can::RawFrame raw =
        (n % 2 == 0) ? tx.encode_next(can::CmdCage{}) : tx.encode_next(can::CmdMode{});
    raw.data[0] ^= 0xFF;  // the E2E CRC byte
    if (!board.host_can().send(can::to_hal(raw)).has_value()) {
      break;
    }
    ++n;
  }
  board.wire().deliver_due();
}

void BM_FirmwareTasks(benchmark::State& state) {
  const auto variant = static_cast<Variant>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    gimbal::sim::SimConfig config = gimbal::sim::default_config();
    if (variant == Variant::kLatency) {
      config.sensors.ins.latency_s = 0.02;
    }
    auto made = lockstep::SimBoard::create(config);
    if (!made) {
      state.SkipWithError(("board: " + made.error()).c_str());
      return;
    }
    std::unique_ptr<lockstep::SimBoard> board = std::move(*made);
    psim::SimTickWaiter sim_waiter(board->clock(), board.get());
    WakeStampWaiter waiter(sim_waiter);
    MeasurementClock clock(board->clock(), waiter);
    auto firmware =
        std::make_unique<fw::Firmware>(fw::FirmwareDevices{.dtg_spi = board->dtg_spi(),
                                                           .encoder_edges = board->encoder_edges(),
                                                           .can = board->gimbal_can(),
                                                           .torque = board->torque(),
                                                           .clock = board->clock()});
    const fw::FirmwareConfig fc = lockstep::firmware_config_for(config, *board);
    if (auto ok = firmware->start(fc, sim_waiter.min_period_ns()); !ok) {
      state.SkipWithError(("firmware start: " + std::string(firmware->problem().field)).c_str());
      return;
    }
    fw::Scheduler& sched = firmware->scheduler();
    can::HostTransmitter host_tx;
    can::HostReceiver host_rx;
    std::uint64_t task_allocations = 0;  // inside run_once, after the world advanced
    std::uint64_t false_overruns = 0;    // overran although the tick took less than a period
    std::uint64_t longest_overrun_ns = 0;
    auto tick = [&]() -> bool {
      clock.new_tick();
      auto r = sched.run_once(waiter, clock);
      task_allocations +=
          g_allocations.load(std::memory_order_relaxed) - waiter.allocations_at_wake();
      if (!r) {
        return false;
      }
      if (r->overrun) {
        const std::uint64_t real = real_now_ns() - waiter.woke_real_ns();
        longest_overrun_ns = std::max(longest_overrun_ns, real);
        if (real <= sched.period_ns()) {
          ++false_overruns;
        }
      }
      if (!board->started() && board->torque().enabled()) {
        board->start_scenario(board->clock().time_ns());
      }
      (void)can::drain(board->host_can(), host_rx, 4096);
      return true;
    };

    // Boot, ALIGN, then one second into STABILIZE (not measured).
    std::uint64_t warm = 0;
    while (firmware->mode() != fw::Mode::kStabilize && warm < kMaxWarmupTicks) {
      (void)tick();
      ++warm;
    }
    for (int i = 0; i < 2000; ++i) {
      (void)tick();
    }
    if (firmware->mode() != fw::Mode::kStabilize) {
      state.SkipWithError("the firmware did not reach STABILIZE");
      return;
    }
    if (variant == Variant::kFlood) {
      refill_flood(*board, host_tx);
    }
    sched.reset_stats();
    const fw::SchedulerCounters c0 = sched.counters();
    const fw::FirmwareCounters f0 = firmware->counters();
    const std::uint64_t replayed0 = firmware->estimator().counters().replayed_steps;
    const std::uint64_t fused0 = firmware->estimator().counters().fused;
    std::vector<std::uint32_t> tick_ns;
    tick_ns.reserve(kTicks);
    const std::uint64_t allocs0 = g_allocations.load();
    task_allocations = 0;
    false_overruns = 0;
    longest_overrun_ns = 0;
    const std::uint64_t world_allocs0 = waiter.world_allocations();
    const std::uint16_t gain_id = fw::params::find("controller.wn_elevation_hz").value();
    const fw::ParamServiceCounters p0 = firmware->params().counters();
    const fw::ParamLinkCounters l0 = firmware->param_link().counters();
    std::uint64_t requests_sent = 0;
    state.ResumeTiming();

    for (std::uint64_t k = 0; k < kTicks; ++k) {
      if (k != 0 && k % kTicksPerBlock == 0) {
        // Between two ticks (the measured windows start at the wake-up): lets a SCHED_FIFO
        // run stay below the kernel's RT throttling (950 ms of every 1 s by default), which
        // would otherwise stop the process for ~50 ms once a second.
        state.PauseTiming();
        std::this_thread::sleep_for(kBlockPause);
        state.ResumeTiming();
      }
      if (variant == Variant::kParams && k % 2 == 0) {
        state.PauseTiming();
        (void)board->host_can().send(
            can::to_hal(host_tx.encode_next(param_traffic(requests_sent++, gain_id))));
        state.ResumeTiming();
      }
      if (!tick()) {
        state.SkipWithError("scheduler: wait failed");
        return;
      }
      const std::uint64_t whole = clock.last_ns() - clock.first_ns();
      tick_ns.push_back(static_cast<std::uint32_t>(std::min<std::uint64_t>(whole, UINT32_MAX)));
      if (variant == Variant::kFlood) {
        refill_flood(*board, host_tx);
      }
    }

    state.PauseTiming();
    const std::uint64_t allocs = g_allocations.load() - allocs0;
    const fw::SchedulerCounters& c1 = sched.counters();
    const fw::FirmwareCounters& f1 = firmware->counters();
    report_stats(state, "inner", sched.task_exec(fw::Firmware::kInnerTask));
    report_stats(state, "estimator", sched.task_exec(fw::Firmware::kEstimatorTask));
    report_stats(state, "telemetry", sched.task_exec(fw::Firmware::kTelemetryTask));
    report_stats(state, "health", sched.task_exec(fw::Firmware::kHealthTask));
    const double tick_mean = tick_ns.empty()
                                 ? 0.0
                                 : static_cast<double>(std::accumulate(
                                       tick_ns.begin(), tick_ns.end(), std::uint64_t{0})) /
                                       static_cast<double>(tick_ns.size());
    state.counters["tick_p50_ns"] = exact_percentile(tick_ns, 50);
    state.counters["tick_p99_ns"] = exact_percentile(tick_ns, 99);
    state.counters["tick_p99.9_ns"] = exact_percentile(tick_ns, 99.9);
    state.counters["tick_max_ns"] = tick_ns.empty() ? 0.0 : static_cast<double>(tick_ns.back());
    state.counters["tick_mean_ns"] = tick_mean;
    state.counters["overruns"] = static_cast<double>(c1.overruns - c0.overruns);
    state.counters["skipped_ticks"] = static_cast<double>(c1.skipped_ticks - c0.skipped_ticks);
    state.counters["false_overruns"] = static_cast<double>(false_overruns);
    state.counters["longest_overrun_tick_ns"] = static_cast<double>(longest_overrun_ns);
    state.counters["allocations_total"] = static_cast<double>(allocs);
    state.counters["allocations_in_tasks"] = static_cast<double>(task_allocations);
    state.counters["allocations_in_world"] =
        static_cast<double>(waiter.world_allocations() - world_allocs0);
    state.counters["can_frames_read"] =
        static_cast<double>(f1.can_frames_read - f0.can_frames_read);
    state.counters["can_budget_exhausted_ticks"] =
        static_cast<double>(f1.can_budget_exhausted - f0.can_budget_exhausted);
    state.counters["commands_rejected"] =
        static_cast<double>(f1.commands_rejected - f0.commands_rejected);
    state.counters["ins_samples"] = static_cast<double>(f1.ins_samples - f0.ins_samples);
    state.counters["fused"] = static_cast<double>(firmware->estimator().counters().fused - fused0);
    state.counters["replayed_steps"] =
        static_cast<double>(firmware->estimator().counters().replayed_steps - replayed0);
    state.counters["param_requests"] =
        static_cast<double>(firmware->param_link().counters().requests - l0.requests);
    state.counters["param_answered"] =
        static_cast<double>(firmware->param_link().counters().answered - l0.answered);
    state.counters["param_applied"] =
        static_cast<double>(firmware->params().counters().applied - p0.applied);
    state.counters["stabilize_at_end"] = firmware->mode() == fw::Mode::kStabilize ? 1.0 : 0.0;
    const bool overran_falsely = false_overruns != 0;
    const bool left = firmware->mode() != fw::Mode::kStabilize;
    firmware.reset();
    board.reset();
    state.ResumeTiming();
    if (overran_falsely) {
      state.SkipWithError("an overrun in a tick shorter than a period: the measurement clock");
      return;
    }
    if (left) {
      state.SkipWithError("the firmware left STABILIZE during the run");
      return;
    }
  }
}

void Args(benchmark::internal::Benchmark* b) {
  b->ArgName("variant");
  for (int v : {0, 1, 2, 3}) {
    b->Arg(v);
  }
  b->Iterations(1)->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_FirmwareTasks)->Apply(Args);

}  // namespace

BENCHMARK_MAIN();
