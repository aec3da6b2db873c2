// gimbal-rt-latency: the scheduler's wake-up lateness on CLOCK_MONOTONIC against cyclictest,
// in one run, at the same priority, period, loop count, affinity and memory locking
// (docs/performance.md, "Scheduler wake-up lateness against cyclictest").
//
// Exit status: 0 measured (whether or not the 1.2 target holds), 1 a run failed, 2 bad
// command line or real-time config.
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <expected>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/realtime.hpp"
#include "gimbal/platform/linux/tick_waiter.hpp"
#include "gimbal/tools/rt_latency/cyclictest_output.hpp"
#include "gimbal/tools/rt_latency/latency_histogram.hpp"
#include "gimbal/tools/rt_latency/phase_plan.hpp"

namespace {

namespace fw = gimbal::fw;
namespace linux_os = gimbal::platform::linux_os;
using gimbal::tools::rt_latency::LatencyHistogram;
using gimbal::tools::rt_latency::PhasePlan;

constexpr double kTargetRatio = 1.2;

struct Options {
  std::uint64_t period_us = 500;
  std::uint64_t loops = 20'000;
  int priority = 80;
  int cpu = -1;
  bool mlock = false;
  std::size_t prefault_kb = 256;
  std::size_t hist_us = 10'000;
  unsigned rounds = 1;
  std::string cyclictest = "cyclictest";
  /// >= 0: cyclictest runs at the same time as the scheduler, pinned to this CPU, so that a
  /// stall of the whole (virtual) machine hits both measurements alike.
  int concurrent_cpu = -1;
  /// Concurrent runs: each grid's offset from the whole seconds of CLOCK_MONOTONIC, swapped
  /// every round (PhasePlan); -1: the default.
  std::int64_t scheduler_phase_us = -1;
  std::int64_t cyclictest_phase_us = -1;
  std::string json_path;
};

/// The near-empty task: records the tick's lateness in whole us (as cyclictest does).
class LatenessProbe final : public fw::Task {
 public:
  explicit LatenessProbe(LatencyHistogram& h) : h_(h) {}
  void run(const fw::TickInfo& tick) override {
    const std::uint64_t late_ns =
        tick.wake_ns > tick.deadline_ns ? tick.wake_ns - tick.deadline_ns : 0;
    h_.add_us(late_ns / 1000);
    if (late_ns >= max_late_ns) {
      max_late_ns = late_ns;
      max_index = tick.index;
    }
  }
  std::uint64_t max_late_ns = 0;
  std::uint64_t max_index = 0;  ///< grid index of the latest wake-up (0 = the first tick)

 private:
  LatencyHistogram& h_;
};

struct SchedulerRun {
  LatencyHistogram lateness;
  fw::SchedulerCounters counters{};
  fw::TimingStats stats{};  // the scheduler's own lateness statistics (1-us buckets)
  std::uint64_t max_index = 0;
};

/// first_deadline_ns 0: one period from now.
std::expected<SchedulerRun, std::string> run_scheduler(const Options& o, std::uint64_t loops,
                                                       std::uint64_t first_deadline_ns) {
  SchedulerRun out{LatencyHistogram(o.hist_us)};
  linux_os::LinuxTickWaiter waiter;
  linux_os::LinuxMonotonicClock clock;
  fw::Scheduler sched;
  fw::SchedulerConfig c;
  c.base_period_ns = o.period_us * 1000;
  c.policy = fw::OverrunPolicy::kSkip;  // what cyclictest does after a late wake-up
  c.fatal_consecutive_overruns = 0;
  c.lateness_bucket_ns = 1000;
  if (auto r = sched.configure(c, waiter.min_period_ns()); !r) {
    return std::unexpected(fmt::format("scheduler: {} (period {} us, the waiter keeps >= {} ns)",
                                       fw::to_string(r.error()), o.period_us,
                                       waiter.min_period_ns()));
  }
  LatenessProbe probe(out.lateness);
  if (auto r = sched.add_task(probe, fw::TaskSpec{"probe"}); !r) {
    return std::unexpected(std::string("scheduler: ") + fw::to_string(r.error()));
  }
  sched.start(first_deadline_ns != 0 ? first_deadline_ns : clock.now_ns() + c.base_period_ns);
  if (auto r = sched.run(waiter, clock, loops); !r) {
    return std::unexpected(std::string("scheduler: ") + fw::to_string(r.error()));
  }
  out.counters = sched.counters();
  out.stats = sched.lateness();
  out.max_index = probe.max_index;
  return out;
}

/// cyclictest_phase_us < 0: not aligned (alternating runs).
std::vector<std::string> cyclictest_args(const Options& o, std::uint64_t loops,
                                         std::int64_t cyclictest_phase_us) {
  std::vector<std::string> a{o.cyclictest,
                             "-t1",
                             fmt::format("-p{}", o.priority),
                             fmt::format("-i{}", o.period_us),
                             fmt::format("-l{}", loops),
                             "-q",
                             fmt::format("--histogram={}", o.hist_us)};
  if (o.priority == 0) {
    a.emplace_back("--policy=other");  // cyclictest's -p0 alone runs SCHED_FIFO 2
  }
  if (o.mlock) {
    a.emplace_back("-m");
  }
  const int cpu = o.concurrent_cpu >= 0 ? o.concurrent_cpu : o.cpu;
  if (cpu >= 0) {
    a.push_back(fmt::format("-a{}", cpu));
  }
  if (cyclictest_phase_us >= 0) {
    a.push_back(fmt::format("--secaligned={}", cyclictest_phase_us));
  }
  return a;
}

/// A child started with its standard output on a pipe.
struct Spawned {
  pid_t pid = 0;
  int fd = -1;
  std::string program;
};

/// Starts cyclictest (no shell) with its standard output captured.
std::expected<Spawned, std::string> start_captured(const std::vector<std::string>& args) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    return std::unexpected(fmt::format("pipe: {}", std::strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::vector<char*> argv;
  for (const std::string& s : args) {
    argv.push_back(const_cast<char*>(s.c_str()));
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    return std::unexpected(fmt::format("cannot start {}: {}", args[0], std::strerror(rc)));
  }
  return Spawned{pid, fds[0], args[0]};
}

/// Reads the child's standard output to the end and waits for it.
std::expected<std::string, std::string> finish_captured(const Spawned& child) {
  std::string out;
  char buf[65536];
  for (;;) {
    const ssize_t n = read(child.fd, buf, sizeof(buf));
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(child.fd);
  int status = 0;
  while (waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return std::unexpected(fmt::format("{} failed (status {})", child.program, status));
  }
  return out;
}

nlohmann::json figures(const LatencyHistogram& h) {
  return {{"samples", h.count},
          {"min_us", h.min_us},
          {"mean_us", h.mean_us()},
          {"p50_us", h.percentile_us(50.0)},
          {"p99_us", h.percentile_us(99.0)},
          {"p999_us", h.percentile_us(99.9)},
          {"max_us", h.max_us},
          {"over_range", h.overflow}};
}

double ratio(std::uint64_t a, std::uint64_t b) {
  return b == 0 ? (a == 0 ? 1.0 : 1e9) : static_cast<double>(a) / static_cast<double>(b);
}

/// Holds /dev/cpu_dma_latency at 0 us while open, as cyclictest does during its run, so that
/// both runs see the same power-management state.
class DmaLatencyHold {
 public:
  DmaLatencyHold() {
    fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (fd_ >= 0) {
      const std::int32_t zero = 0;
      held_ = write(fd_, &zero, sizeof(zero)) == static_cast<ssize_t>(sizeof(zero));
    }
  }
  ~DmaLatencyHold() {
    if (fd_ >= 0) {
      close(fd_);
    }
  }
  DmaLatencyHold(const DmaLatencyHold&) = delete;
  DmaLatencyHold& operator=(const DmaLatencyHold&) = delete;
  [[nodiscard]] bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Scheduler wake-up lateness (LinuxTickWaiter) against cyclictest, same run"};
  app.add_option("--period-us", o.period_us, "tick period, us")->check(CLI::Range(100, 1'000'000));
  app.add_option("--loops", o.loops, "ticks of each (split over --rounds)")
      ->check(CLI::Range(1, 100'000'000));
  app.add_option("--priority", o.priority, "SCHED_FIFO priority, 0 = SCHED_OTHER")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.cpu, "pin both to this CPU (-1: leave)");
  app.add_flag("--mlock", o.mlock, "mlockall (both)");
  app.add_option("--prefault-kb", o.prefault_kb, "stack to prefault, KiB");
  app.add_option("--hist-us", o.hist_us, "histogram range, us (1-us buckets)")
      ->check(CLI::Range(1, 1'000'000));
  app.add_option("--rounds", o.rounds, "alternate scheduler and cyclictest this many times")
      ->check(CLI::Range(1, 1000));
  app.add_option("--cyclictest", o.cyclictest, "cyclictest program");
  app.add_option("--concurrent-cpu", o.concurrent_cpu,
                 "run cyclictest at the same time as the scheduler, pinned to this CPU");
  app.add_option("--scheduler-phase-us", o.scheduler_phase_us,
                 "concurrent runs: the scheduler's grid this long after whole seconds in even "
                 "rounds, cyclictest's in odd rounds (default: a quarter of the period)");
  app.add_option("--cyclictest-phase-us", o.cyclictest_phase_us,
                 "concurrent runs: cyclictest's grid this long after whole seconds in even "
                 "rounds, the scheduler's in odd rounds (default: three quarters of the period)");
  app.add_option("--json", o.json_path, "write the figures to this file");
  CLI11_PARSE(app, argc, argv);
  const auto plan = PhasePlan::make(o.period_us, o.scheduler_phase_us, o.cyclictest_phase_us);
  if (o.concurrent_cpu >= 0 && !plan) {
    fmt::print(stderr, "gimbal-rt-latency: --concurrent-cpu: {}\n", plan.error());
    return 2;
  }

  linux_os::RealtimeConfig rt;
  rt.fifo_priority = o.priority;
  rt.lock_memory = o.mlock;
  rt.prefault_stack_bytes = o.prefault_kb * 1024;
  if (o.cpu >= 0) {
    rt.cpus = {o.cpu};
  }
  const auto report = linux_os::apply_realtime(rt);
  if (!report) {
    fmt::print(stderr, "gimbal-rt-latency: {}\n", report.error().message);
    return 2;
  }
  fmt::print("real-time set-up: {}\n", report->summary());
  for (const std::string& w : report->warnings) {
    fmt::print("warning: {}\n", w);
  }
  const DmaLatencyHold dma;

  LatencyHistogram sched_all(o.hist_us);
  LatencyHistogram cyc_all(o.hist_us);
  fw::SchedulerCounters counters{};
  std::uint64_t sched_stats_max_ns = 0;
  std::uint64_t max_round = 0;
  std::uint64_t max_index = 0;
  std::string cyc_command;
  const bool concurrent_run = o.concurrent_cpu >= 0;
  for (unsigned r = 0; r < o.rounds; ++r) {
    const std::uint64_t loops = o.loops / o.rounds + (r < o.loops % o.rounds ? 1 : 0);
    const auto args = cyclictest_args(
        o, loops,
        concurrent_run ? static_cast<std::int64_t>(plan->for_round(r).cyclictest_us) : -1);
    cyc_command = fmt::format("{}", fmt::join(args, " "));
    std::expected<Spawned, std::string> concurrent;
    std::uint64_t first_deadline_ns = 0;
    if (concurrent_run) {
      concurrent = start_captured(args);
      if (!concurrent) {
        fmt::print(stderr, "gimbal-rt-latency: {}\n", concurrent.error());
        return 1;
      }
      first_deadline_ns = plan->first_deadline_ns(r, linux_os::LinuxMonotonicClock{}.now_ns());
    }
    auto s = run_scheduler(o, loops, first_deadline_ns);
    if (!s) {
      fmt::print(stderr, "gimbal-rt-latency: {}\n", s.error());
      return 1;
    }
    sched_all.merge(s->lateness);
    counters.ticks += s->counters.ticks;
    counters.overruns += s->counters.overruns;
    counters.skipped_ticks += s->counters.skipped_ticks;
    if (s->stats.max_ns >= sched_stats_max_ns) {
      sched_stats_max_ns = s->stats.max_ns;
      max_round = r;
      max_index = s->max_index;
    }

    if (!concurrent_run) {
      concurrent = start_captured(args);  // alternating: cyclictest after the scheduler
      if (!concurrent) {
        fmt::print(stderr, "gimbal-rt-latency: {}\n", concurrent.error());
        return 1;
      }
    }
    auto text = finish_captured(*concurrent);
    if (!text) {
      fmt::print(stderr, "gimbal-rt-latency: {}\n", text.error());
      return 1;
    }
    auto parsed = gimbal::tools::rt_latency::parse_cyclictest_histogram(*text);
    if (!parsed) {
      fmt::print(stderr, "gimbal-rt-latency: cyclictest output: {}\n", parsed.error());
      return 1;
    }
    cyc_all.merge(parsed->front());
  }

  const double r99 = ratio(sched_all.percentile_us(99.0), cyc_all.percentile_us(99.0));
  const double rmax = ratio(sched_all.max_us, cyc_all.max_us);
  fmt::print("period {} us, {} loops in {} round(s), priority {}, cpu {}, mlock {}\n", o.period_us,
             o.loops, o.rounds, o.priority, o.cpu, o.mlock ? "on" : "off");
  if (concurrent_run) {
    fmt::print(
        "concurrent: cyclictest on cpu {}; wake-ups {} us (scheduler) and {} us (cyclictest) "
        "after whole seconds in even rounds, swapped in odd rounds\n",
        o.concurrent_cpu, plan->base().scheduler_us, plan->base().cyclictest_us);
  }
  fmt::print("{:<12} {:>9} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9}\n", "lateness us", "samples", "min",
             "mean", "p50", "p99", "p99.9", "max");
  for (const auto& [name, h] :
       {std::pair{"scheduler", &sched_all}, std::pair{"cyclictest", &cyc_all}}) {
    fmt::print("{:<12} {:>9} {:>8} {:>8.1f} {:>8} {:>8} {:>9} {:>9}\n", name, h->count, h->min_us,
               h->mean_us(), h->percentile_us(50.0), h->percentile_us(99.0), h->percentile_us(99.9),
               h->max_us);
  }
  fmt::print("ratio scheduler/cyclictest: p99 {:.2f}, max {:.2f} (target <= {}): {}\n", r99, rmax,
             kTargetRatio, r99 <= kTargetRatio && rmax <= kTargetRatio ? "met" : "NOT met");
  fmt::print(
      "scheduler: {} overruns, {} skipped ticks; its own TimingStats max {} ns, at grid tick {} "
      "of round {}\n",
      counters.overruns, counters.skipped_ticks, sched_stats_max_ns, max_index, max_round);

  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["config"] = {{"period_us", o.period_us},
                   {"loops", o.loops},
                   {"rounds", o.rounds},
                   {"priority", o.priority},
                   {"cpu", o.cpu},
                   {"mlock", o.mlock},
                   {"prefault_kb", o.prefault_kb},
                   {"hist_us", o.hist_us},
                   {"concurrent_cpu", o.concurrent_cpu}};
    if (concurrent_run) {  // the phases mean nothing in alternating runs
      j["config"]["scheduler_phase_us"] = plan->base().scheduler_us;
      j["config"]["cyclictest_phase_us"] = plan->base().cyclictest_us;
    }
    j["realtime"] = {{"applied", report->summary()},
                     {"warnings", report->warnings},
                     {"cpu_dma_latency_held", dma.held()}};
    j["scheduler"] = figures(sched_all);
    j["scheduler"]["overruns"] = counters.overruns;
    j["scheduler"]["skipped_ticks"] = counters.skipped_ticks;
    j["scheduler"]["max_at"] = {{"round", max_round}, {"grid_tick", max_index}};
    j["cyclictest"] = figures(cyc_all);
    j["cyclictest"]["command"] = cyc_command;
    j["ratio"] = {{"p99", r99},
                  {"max", rmax},
                  {"target", kTargetRatio},
                  {"p99_met", r99 <= kTargetRatio},
                  {"max_met", rmax <= kTargetRatio}};
    std::ofstream f(o.json_path);
    f << j.dump(2) << "\n";
    if (!f) {
      fmt::print(stderr, "gimbal-rt-latency: cannot write {}\n", o.json_path);
      return 1;
    }
  }
  return 0;
}
