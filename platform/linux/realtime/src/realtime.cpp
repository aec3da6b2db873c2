#include "gimbal/platform/linux/realtime.hpp"

#include <alloca.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <pthread.h>
#include <sched.h>
#include <string>
#include <sys/mman.h>
#include <unistd.h>

namespace gimbal::platform::linux_os {

namespace {

// Left untouched below the prefaulted region: the frames of prefault_stack() itself, signal
// handlers, and the libc calls made after it.
constexpr std::size_t kStackMarginBytes = 64 * 1024;

std::string errno_text(int err) { return fmt::format("{} ({})", std::strerror(err), err); }

/// The calling thread's stack size, 0 if unknown.
std::size_t thread_stack_bytes() {
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) {
    return 0;
  }
  void* addr = nullptr;
  std::size_t size = 0;
  const int rc = pthread_attr_getstack(&attr, &addr, &size);
  pthread_attr_destroy(&attr);
  return rc == 0 ? size : 0;
}

/// VmLck of /proc/self/status in kB; -1 if it cannot be read (then taken as locked).
long locked_memory_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) {
      return std::strtol(line.c_str() + 6, nullptr, 10);
    }
  }
  return -1;
}

std::string allowed_cpus_text(const cpu_set_t& set) {
  std::vector<int> cpus;
  for (int i = 0; i < CPU_SETSIZE; ++i) {
    if (CPU_ISSET(static_cast<std::size_t>(i), &set)) {
      cpus.push_back(i);
    }
  }
  return fmt::format("{}", fmt::join(cpus, ","));
}

}  // namespace

std::string RealtimeReport::summary() const {
  std::vector<std::string> parts;
  parts.push_back(fifo_applied ? fmt::format("SCHED_FIFO {}", fifo_priority) : "SCHED_OTHER");
  if (memory_locked) {
    parts.emplace_back("mlockall");
  }
  if (prefaulted_stack_bytes > 0) {
    parts.push_back(fmt::format("stack {} B prefaulted", prefaulted_stack_bytes));
  }
  if (affinity_applied) {
    parts.push_back(fmt::format("CPUs {}", fmt::join(cpus, ",")));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::expected<void, RealtimeError> check_realtime_config(const RealtimeConfig& c) {
  if (c.fifo_priority != 0) {
    const int lo = sched_get_priority_min(SCHED_FIFO);
    const int hi = sched_get_priority_max(SCHED_FIFO);
    if (c.fifo_priority < 1 || c.fifo_priority > 99 || c.fifo_priority < lo ||
        c.fifo_priority > hi) {
      return std::unexpected(RealtimeError{
          RealtimeError::Kind::kBadPriority,
          fmt::format("realtime priority {}: SCHED_FIFO takes 1..99 (0 leaves SCHED_OTHER)",
                      c.fifo_priority)});
    }
  }
  if (!c.cpus.empty()) {
    const long configured = sysconf(_SC_NPROCESSORS_CONF);
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    const bool have_allowed = sched_getaffinity(0, sizeof(allowed), &allowed) == 0;
    for (const int cpu : c.cpus) {
      if (cpu < 0 || cpu >= CPU_SETSIZE || (configured > 0 && cpu >= configured)) {
        return std::unexpected(
            RealtimeError{RealtimeError::Kind::kUnknownCpu,
                          fmt::format("realtime cpu {}: no such CPU (this machine has CPUs 0..{})",
                                      cpu, configured - 1)});
      }
      if (have_allowed && !CPU_ISSET(static_cast<std::size_t>(cpu), &allowed)) {
        return std::unexpected(
            RealtimeError{RealtimeError::Kind::kUnknownCpu,
                          fmt::format("realtime cpu {}: not in the CPUs this process may use ({})",
                                      cpu, allowed_cpus_text(allowed))});
      }
    }
  }
  if (c.prefault_stack_bytes > 0) {
    const std::size_t stack = thread_stack_bytes();
    // Written so that no sum can wrap around (a config may give any size_t).
    if (stack != 0 && (c.prefault_stack_bytes > stack ||
                       stack - c.prefault_stack_bytes < 2 * kStackMarginBytes)) {
      return std::unexpected(RealtimeError{
          RealtimeError::Kind::kBadStackSize,
          fmt::format("realtime prefault_stack_bytes {}: the thread's stack is {} bytes (at "
                      "most {} can be prefaulted)",
                      c.prefault_stack_bytes, stack,
                      stack > 2 * kStackMarginBytes ? stack - 2 * kStackMarginBytes : 0)});
    }
  }
  return {};
}

// noinline: the alloca'd block must be this function's frame, below the caller's.
[[gnu::noinline]] std::size_t prefault_stack(std::size_t bytes) {
  if (bytes == 0) {
    return 0;
  }
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  auto* block = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += page) {
    block[i] = 0;
  }
  block[bytes - 1] = 0;
  return bytes;
}

std::expected<RealtimeReport, RealtimeError> apply_realtime(const RealtimeConfig& c) {
  if (auto ok = check_realtime_config(c); !ok) {
    return std::unexpected(ok.error());
  }
  RealtimeReport report;

  if (!c.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int cpu : c.cpus) {
      CPU_SET(static_cast<std::size_t>(cpu), &set);
    }
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      report.affinity_applied = true;
      report.cpus = c.cpus;
    } else {
      report.warnings.push_back(
          fmt::format("CPU affinity {} not applied: pthread_setaffinity_np: {}",
                      fmt::join(c.cpus, ","), errno_text(rc)));
    }
  }

  if (c.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      // Trust the kernel's count, not the return value: the sanitizers intercept mlockall as
      // a no-op that returns 0.
      const long locked_kb = locked_memory_kb();
      report.memory_locked = locked_kb != 0;
      if (!report.memory_locked) {
        report.warnings.emplace_back(
            "memory not locked: mlockall returned 0 but /proc/self/status shows VmLck 0 kB "
            "(intercepted, e.g. by a sanitizer build)");
      }
    } else {
      const int err = errno;
      report.warnings.push_back(fmt::format(
          "memory not locked: mlockall: {}{}", errno_text(err),
          err == EPERM || err == ENOMEM
              ? " (needs CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK, ulimit -l); pages may fault"
              : ""));
    }
  }

  report.prefaulted_stack_bytes = prefault_stack(c.prefault_stack_bytes);

  if (c.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = c.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (rc == 0) {
      report.fifo_applied = true;
      report.fifo_priority = c.fifo_priority;
    } else {
      report.warnings.push_back(fmt::format(
          "SCHED_FIFO priority {} not applied, running SCHED_OTHER: pthread_setschedparam: {}{}",
          c.fifo_priority, errno_text(rc),
          rc == EPERM ? " (needs CAP_SYS_NICE or RLIMIT_RTPRIO >= the priority, ulimit -r)" : ""));
    }
  }
  return report;
}

}  // namespace gimbal::platform::linux_os
