// Scheduler: the firmware's fixed-rate, multi-rate, deterministic loop
// (docs/firmware/scheduler.md).
//
// - One base period; tick k's deadline is first_deadline_ns + k * base_period_ns (the grid).
// - A task's slots are the indices with index % divider == phase. A task runs at a tick whose
//   index is one of its slots, or, after the policy skipped ticks, at the first tick after a
//   skipped slot (once, however many of its slots were skipped): a slow task (health, the
//   estimator) never waits for a slot the grid will not reach. In a tick the tasks run in
//   registration order.
// - Each tick: wait for the deadline (hal::TickWaiter), record the lateness (wake - deadline),
//   run the due tasks, timing each with the injected clock. The tick overruns when the clock
//   read after its last task is later than the next tick's deadline; OverrunPolicy says what
//   happens next. The stall verdict is live (stalled()): true while the last
//   fatal_consecutive_overruns ticks all overran, and during a tick that woke more than
//   fatal_lateness_ns after its deadline (set before its tasks run, so they see it); the
//   firmware turns it into SAFE. fatal_overrun() latches the first verdict until start().
// Portable core: no heap, no exceptions, no clock reads other than the injected clock.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <limits>

#include "gimbal/firmware/scheduler/timing_stats.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/result.hpp"
#include "gimbal/hal/tick_waiter.hpp"

namespace gimbal::fw {

inline constexpr std::size_t kMaxTasks = 8;
/// run(): no tick limit (runs until *stop, or an error).
inline constexpr std::uint64_t kRunForever = std::numeric_limits<std::uint64_t>::max();

enum class OverrunPolicy : std::uint8_t {
  kSkip,     ///< drop the deadlines already missed; stay on the original grid
  kCatchUp,  ///< run the next tick at once; no tick lost
};

struct SchedulerConfig {
  std::uint64_t base_period_ns = 500'000;
  OverrunPolicy policy = OverrunPolicy::kSkip;
  std::uint32_t fatal_consecutive_overruns = 10;  ///< 0 = never fatal
  std::uint64_t fatal_lateness_ns = 0;            ///< a wake-up this late is a stall; 0 = never
  std::uint64_t exec_bucket_ns = 100;             ///< histogram bucket of the task times
  std::uint64_t lateness_bucket_ns = 1000;        ///< histogram bucket of the lateness
};

struct TickInfo {
  std::uint64_t index;        ///< tick number on the grid (skipped ticks count)
  std::uint64_t deadline_ns;  ///< first_deadline_ns + index * period
  std::uint64_t wake_ns;      ///< what the waiter returned
};

class Task {
 public:
  virtual ~Task() = default;
  virtual void run(const TickInfo& tick) = 0;
};

struct TaskSpec {
  const char* name = "";  ///< kept by pointer: must outlive the scheduler (a literal)
  std::uint32_t divider = 1;
  std::uint32_t phase = 0;  ///< runs at ticks with index % divider == phase
};

enum class SchedulerError : std::uint8_t {
  kBadPeriod,         ///< base_period_ns == 0
  kPeriodBelowClock,  ///< base_period_ns below the waiter's min_period_ns
  kTooManyTasks,      ///< more than kMaxTasks
  kBadDivider,        ///< divider == 0
  kBadPhase,          ///< phase >= divider
  kNotConfigured,     ///< run before a successful configure() and start()
  kWaitFailed,        ///< the waiter returned an error (the tick was not run; retry is safe)
  kBadBucketWidth,    ///< exec_bucket_ns or lateness_bucket_ns == 0
};

[[nodiscard]] const char* to_string(SchedulerError e);

struct SchedulerCounters {
  std::uint64_t ticks = 0;           ///< ticks run
  std::uint64_t overruns = 0;        ///< ticks that finished after the next deadline
  std::uint64_t skipped_ticks = 0;   ///< grid ticks dropped by kSkip
  std::uint64_t stalls = 0;          ///< ticks that woke more than fatal_lateness_ns late
  std::uint64_t late_task_runs = 0;  ///< task runs moved to the tick after a skipped slot
  std::uint32_t consecutive_overruns = 0;
  std::uint32_t max_consecutive_overruns = 0;
};

struct TickOutcome {
  std::uint64_t index;    ///< the tick that ran
  bool overrun;           ///< it finished after the next tick's deadline
  std::uint32_t skipped;  ///< grid ticks dropped after it (kSkip), saturated at UINT32_MAX
};

class Scheduler {
 public:
  /// Checks and takes the config; clears the statistics, the counters and the grid (start()
  /// again). Registered tasks stay. A refused config leaves the scheduler as it was.
  gimbal::Result<void, SchedulerError> configure(const SchedulerConfig& c,
                                                 std::uint64_t min_period_ns);
  /// Registers a task (registration order = run order in a tick); returns its index.
  gimbal::Result<std::size_t, SchedulerError> add_task(Task& task, const TaskSpec& spec);
  /// Sets the grid origin (tick 0's deadline) and clears statistics, counters and the fatal
  /// flag.
  void start(std::uint64_t first_deadline_ns);
  /// Waits for the next tick's deadline, runs its due tasks, applies the overrun policy.
  gimbal::Result<TickOutcome, SchedulerError> run_once(hal::TickWaiter& waiter,
                                                       hal::MonotonicClock& clock);
  /// run_once() max_ticks times (kRunForever: no limit), stopping early when *stop is true
  /// (checked before each tick) or at the first error. A fatal overrun does not stop it: the
  /// tasks (health, modes) must still run to go SAFE.
  gimbal::Result<void, SchedulerError> run(hal::TickWaiter& waiter, hal::MonotonicClock& clock,
                                           std::uint64_t max_ticks,
                                           const std::atomic<bool>* stop = nullptr);

  [[nodiscard]] std::size_t task_count() const { return task_count_; }
  /// i < task_count(); otherwise "" / an empty TimingStats / 0.
  [[nodiscard]] const char* task_name(std::size_t i) const;
  [[nodiscard]] const TimingStats& task_exec(std::size_t i) const;
  [[nodiscard]] std::uint64_t task_runs(std::size_t i) const;
  [[nodiscard]] std::uint32_t task_divider(std::size_t i) const;
  [[nodiscard]] std::uint32_t task_phase(std::size_t i) const;

  /// wake_ns - deadline_ns of every tick (0 if the waiter woke early).
  [[nodiscard]] const TimingStats& lateness() const { return lateness_; }
  [[nodiscard]] const SchedulerCounters& counters() const { return counters_; }
  /// The live verdict: the last fatal_consecutive_overruns ticks all overran, or the current
  /// (or last) tick woke more than fatal_lateness_ns late. Clears once a tick keeps time.
  [[nodiscard]] bool stalled() const { return stalled_now_ || consecutive_fatal(); }
  /// Latched at the first stalled() verdict (cleared by start()).
  [[nodiscard]] bool fatal_overrun() const { return fatal_; }

  /// Clears the timing statistics (lateness, task times, task run counts); keeps the counters,
  /// the grid and the fatal flag (a telemetry window uses it).
  void reset_stats();
  [[nodiscard]] std::uint64_t period_ns() const { return config_.base_period_ns; }
  [[nodiscard]] std::uint64_t next_deadline_ns() const { return next_deadline_ns_; }
  [[nodiscard]] std::uint64_t next_index() const { return next_index_; }
  [[nodiscard]] bool configured() const { return configured_; }
  [[nodiscard]] const SchedulerConfig& config() const { return config_; }

 private:
  struct Slot {
    Task* task = nullptr;
    const char* name = "";
    std::uint32_t divider = 1;
    std::uint32_t phase = 0;
    TimingStats exec{};
    std::uint64_t runs = 0;
  };

  void clear_run_state();
  [[nodiscard]] bool consecutive_fatal() const {
    return config_.fatal_consecutive_overruns != 0 &&
           counters_.consecutive_overruns >= config_.fatal_consecutive_overruns;
  }
  /// A slot of the task (index % divider == phase) in (last_index_, index].
  [[nodiscard]] bool due(const Slot& slot, std::uint64_t index) const;

  SchedulerConfig config_{};
  bool configured_ = false;
  bool started_ = false;
  bool fatal_ = false;
  bool stalled_now_ = false;
  bool have_last_index_ = false;
  std::uint64_t last_index_ = 0;  ///< the index of the last tick run
  std::array<Slot, kMaxTasks> slots_{};
  std::size_t task_count_ = 0;
  TimingStats lateness_{};
  SchedulerCounters counters_{};
  std::uint64_t next_index_ = 0;
  std::uint64_t next_deadline_ns_ = 0;
};

}  // namespace gimbal::fw
