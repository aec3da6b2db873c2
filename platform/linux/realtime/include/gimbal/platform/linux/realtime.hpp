// Real-time set-up of the calling thread and process on Linux (docs/firmware/scheduler.md):
// CPU affinity, mlockall, a pre-faulted stack and SCHED_FIFO, all from the config.
//
// apply_realtime() first checks the whole config and refuses nonsense before touching
// anything (std::unexpected: a priority outside 1..99, a CPU that does not exist or that the
// process may not run on, a stack prefault larger than the thread's stack). It then applies
// each part in this order: affinity, mlockall(MCL_CURRENT | MCL_FUTURE), stack prefault,
// SCHED_FIFO. A part the process has no right to (EPERM on sched_setscheduler without
// CAP_SYS_NICE or RLIMIT_RTPRIO, EPERM/ENOMEM on mlockall without CAP_IPC_LOCK or enough
// RLIMIT_MEMLOCK) is a warning in the report, not a failure: the process still runs, as an
// ordinary user would, with that part left as it was. memory_locked is taken from the kernel
// (VmLck in /proc/self/status), not from mlockall's return value, which the sanitizers fake.
//
// Scope: affinity and the scheduling policy apply to the calling thread (threads it creates
// afterwards inherit them); mlockall applies to the whole process; the prefault touches the
// calling thread's stack. Call it from the thread that runs the scheduler, before start().
// Host/board Linux code: it allocates (strings, vectors) and is meant for start-up only.
#pragma once

#include <cstddef>
#include <expected>
#include <string>
#include <vector>

namespace gimbal::platform::linux_os {

struct RealtimeConfig {
  int fifo_priority = 0;                 ///< 0 = leave SCHED_OTHER; else SCHED_FIFO at 1..99
  bool lock_memory = false;              ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_bytes = 0;  ///< touch this much of the calling thread's stack
  std::vector<int> cpus;                 ///< empty = leave the affinity
};

struct RealtimeReport {
  bool fifo_applied = false;
  int fifo_priority = 0;  ///< the priority in force if fifo_applied
  bool memory_locked = false;
  std::size_t prefaulted_stack_bytes = 0;
  bool affinity_applied = false;
  std::vector<int> cpus;              ///< the affinity in force if affinity_applied
  std::vector<std::string> warnings;  ///< one line per part that could not be applied

  /// One line: what was applied, e.g. "SCHED_FIFO 80, mlockall, stack 262144 B, CPUs 1".
  [[nodiscard]] std::string summary() const;
};

struct RealtimeError {
  enum class Kind { kBadPriority, kUnknownCpu, kBadStackSize };
  Kind kind;
  std::string message;  ///< names the key and the reason
};

[[nodiscard]] std::expected<RealtimeReport, RealtimeError> apply_realtime(const RealtimeConfig& c);

/// The config check alone (what apply_realtime refuses), without applying anything.
[[nodiscard]] std::expected<void, RealtimeError> check_realtime_config(const RealtimeConfig& c);

/// Writes one byte in every page of the next `bytes` of the calling thread's stack, below the
/// caller's frame, so that later deep calls do not page-fault. Returns the bytes touched.
std::size_t prefault_stack(std::size_t bytes);

}  // namespace gimbal::platform::linux_os
