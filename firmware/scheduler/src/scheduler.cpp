#include "gimbal/firmware/scheduler/scheduler.hpp"

#include <cstdint>
#include <limits>

namespace gimbal::fw {

namespace {
constexpr TimingStats kEmptyStats{};
}  // namespace

const char* to_string(SchedulerError e) {
  switch (e) {
    case SchedulerError::kBadPeriod:
      return "base period is zero";
    case SchedulerError::kPeriodBelowClock:
      return "base period is below what the clock can keep";
    case SchedulerError::kTooManyTasks:
      return "too many tasks";
    case SchedulerError::kBadDivider:
      return "task divider is zero";
    case SchedulerError::kBadPhase:
      return "task phase is not below its divider";
    case SchedulerError::kNotConfigured:
      return "scheduler not configured or not started";
    case SchedulerError::kWaitFailed:
      return "waiting for the tick deadline failed";
    case SchedulerError::kBadBucketWidth:
      return "histogram bucket width is zero";
  }
  return "unknown scheduler error";
}

gimbal::Result<void, SchedulerError> Scheduler::configure(const SchedulerConfig& c,
                                                          std::uint64_t min_period_ns) {
  if (c.base_period_ns == 0) {
    return std::unexpected(SchedulerError::kBadPeriod);
  }
  if (c.base_period_ns < min_period_ns) {
    return std::unexpected(SchedulerError::kPeriodBelowClock);
  }
  if (c.exec_bucket_ns == 0 || c.lateness_bucket_ns == 0) {
    return std::unexpected(SchedulerError::kBadBucketWidth);
  }
  config_ = c;
  configured_ = true;
  started_ = false;
  next_index_ = 0;
  next_deadline_ns_ = 0;
  clear_run_state();
  return {};
}

gimbal::Result<std::size_t, SchedulerError> Scheduler::add_task(Task& task, const TaskSpec& spec) {
  if (task_count_ >= kMaxTasks) {
    return std::unexpected(SchedulerError::kTooManyTasks);
  }
  if (spec.divider == 0) {
    return std::unexpected(SchedulerError::kBadDivider);
  }
  if (spec.phase >= spec.divider) {
    return std::unexpected(SchedulerError::kBadPhase);
  }
  Slot& slot = slots_[task_count_];
  slot.task = &task;
  slot.name = spec.name == nullptr ? "" : spec.name;
  slot.divider = spec.divider;
  slot.phase = spec.phase;
  slot.exec.set_bucket_width(config_.exec_bucket_ns);
  slot.runs = 0;
  return task_count_++;
}

void Scheduler::start(std::uint64_t first_deadline_ns) {
  next_index_ = 0;
  next_deadline_ns_ = first_deadline_ns;
  started_ = true;
  clear_run_state();
}

void Scheduler::clear_run_state() {
  counters_ = SchedulerCounters{};
  fatal_ = false;
  stalled_now_ = false;
  have_last_index_ = false;
  last_index_ = 0;
  lateness_.set_bucket_width(config_.lateness_bucket_ns);
  for (std::size_t i = 0; i < task_count_; ++i) {
    slots_[i].exec.set_bucket_width(config_.exec_bucket_ns);
    slots_[i].runs = 0;
  }
}

void Scheduler::reset_stats() {
  lateness_.reset();
  for (std::size_t i = 0; i < task_count_; ++i) {
    slots_[i].exec.reset();
    slots_[i].runs = 0;
  }
}

gimbal::Result<TickOutcome, SchedulerError> Scheduler::run_once(hal::TickWaiter& waiter,
                                                                hal::MonotonicClock& clock) {
  if (!configured_ || !started_) {
    return std::unexpected(SchedulerError::kNotConfigured);
  }
  const std::uint64_t index = next_index_;
  const std::uint64_t deadline_ns = next_deadline_ns_;
  const auto woke = waiter.wait_until(deadline_ns);
  if (!woke.has_value()) {
    return std::unexpected(SchedulerError::kWaitFailed);
  }
  const std::uint64_t wake_ns = *woke;
  const std::uint64_t late_ns = wake_ns > deadline_ns ? wake_ns - deadline_ns : 0;
  lateness_.add(late_ns);
  // A stall is judged at the wake-up, before the tasks: this tick's tasks see it.
  stalled_now_ = config_.fatal_lateness_ns != 0 && late_ns > config_.fatal_lateness_ns;
  if (stalled_now_) {
    ++counters_.stalls;
    fatal_ = true;
  }

  const TickInfo tick{index, deadline_ns, wake_ns};
  std::uint64_t t_ns = clock.now_ns();
  for (std::size_t i = 0; i < task_count_; ++i) {
    Slot& slot = slots_[i];
    if (!due(slot, index)) {
      continue;
    }
    if (index % slot.divider != slot.phase) {
      ++counters_.late_task_runs;
    }
    slot.task->run(tick);
    const std::uint64_t end_ns = clock.now_ns();
    slot.exec.add(end_ns > t_ns ? end_ns - t_ns : 0);
    ++slot.runs;
    t_ns = end_ns;
  }
  const std::uint64_t finish_ns = t_ns;  // the clock read after the last task
  const std::uint64_t period = config_.base_period_ns;
  ++counters_.ticks;
  last_index_ = index;
  have_last_index_ = true;

  TickOutcome outcome{index, false, 0};
  if (finish_ns <= deadline_ns + period) {
    counters_.consecutive_overruns = 0;
    next_index_ = index + 1;
    next_deadline_ns_ = deadline_ns + period;
    return outcome;
  }

  outcome.overrun = true;
  ++counters_.overruns;
  if (counters_.consecutive_overruns != std::numeric_limits<std::uint32_t>::max()) {
    ++counters_.consecutive_overruns;
  }
  if (counters_.consecutive_overruns > counters_.max_consecutive_overruns) {
    counters_.max_consecutive_overruns = counters_.consecutive_overruns;
  }
  if (consecutive_fatal()) {
    fatal_ = true;
  }

  if (config_.policy == OverrunPolicy::kCatchUp) {
    next_index_ = index + 1;
    next_deadline_ns_ = deadline_ns + period;  // already past: the next wait returns at once
    return outcome;
  }
  // kSkip: the next deadline on the grid that is not already past (a deadline equal to the
  // finish time is not missed). finish > deadline + period, so periods >= 2.
  const std::uint64_t elapsed_ns = finish_ns - deadline_ns;
  const std::uint64_t periods = (elapsed_ns + period - 1) / period;
  const std::uint64_t skipped = periods - 1;
  counters_.skipped_ticks += skipped;
  outcome.skipped = skipped > std::numeric_limits<std::uint32_t>::max()
                        ? std::numeric_limits<std::uint32_t>::max()
                        : static_cast<std::uint32_t>(skipped);
  next_index_ = index + periods;
  next_deadline_ns_ = deadline_ns + periods * period;
  return outcome;
}

gimbal::Result<void, SchedulerError> Scheduler::run(hal::TickWaiter& waiter,
                                                    hal::MonotonicClock& clock,
                                                    std::uint64_t max_ticks,
                                                    const std::atomic<bool>* stop) {
  for (std::uint64_t n = 0; max_ticks == kRunForever || n < max_ticks; ++n) {
    if (stop != nullptr && stop->load(std::memory_order_acquire)) {
      return {};
    }
    const auto outcome = run_once(waiter, clock);
    if (!outcome.has_value()) {
      return std::unexpected(outcome.error());
    }
  }
  return {};
}

bool Scheduler::due(const Slot& slot, std::uint64_t index) const {
  if (!have_last_index_ || index <= last_index_) {
    return index % slot.divider == slot.phase;
  }
  // Slot numbers of index and of the last tick (shifted by divider - phase so that no index
  // below the phase goes negative): a new slot number means a slot lies in between.
  const std::uint64_t shift = slot.divider - slot.phase;
  return (index + shift) / slot.divider != (last_index_ + shift) / slot.divider;
}

const char* Scheduler::task_name(std::size_t i) const {
  return i < task_count_ ? slots_[i].name : "";
}

const TimingStats& Scheduler::task_exec(std::size_t i) const {
  return i < task_count_ ? slots_[i].exec : kEmptyStats;
}

std::uint64_t Scheduler::task_runs(std::size_t i) const {
  return i < task_count_ ? slots_[i].runs : 0;
}

std::uint32_t Scheduler::task_divider(std::size_t i) const {
  return i < task_count_ ? slots_[i].divider : 0;
}

std::uint32_t Scheduler::task_phase(std::size_t i) const {
  return i < task_count_ ? slots_[i].phase : 0;
}

}  // namespace gimbal::fw
