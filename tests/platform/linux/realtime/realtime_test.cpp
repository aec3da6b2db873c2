// apply_realtime(): nonsense refused before anything changes; what is applied is what the
// kernel then reports; without the rights, warnings and not a failure (checked in a forked
// child that drops CAP_SYS_NICE and CAP_IPC_LOCK, with RLIMIT_RTPRIO and RLIMIT_MEMLOCK at 0).
#include "gimbal/platform/linux/realtime.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdint>
#include <fstream>
#include <limits>
#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <string>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace {

using gimbal::platform::linux_os::apply_realtime;
using gimbal::platform::linux_os::prefault_stack;
using gimbal::platform::linux_os::RealtimeConfig;
using gimbal::platform::linux_os::RealtimeError;

int current_policy() {
  int policy = -1;
  sched_param p{};
  pthread_getschedparam(pthread_self(), &policy, &p);
  return policy;
}

TEST(Realtime, RefusesAPriorityOutside1To99) {
  for (const int prio : {-1, 100, 1000}) {
    RealtimeConfig c;
    c.fifo_priority = prio;
    c.cpus = {0};
    const auto r = apply_realtime(c);
    ASSERT_FALSE(r.has_value()) << prio;
    EXPECT_EQ(r.error().kind, RealtimeError::Kind::kBadPriority);
    EXPECT_NE(r.error().message.find("1..99"), std::string::npos) << r.error().message;
  }
  EXPECT_EQ(current_policy(), SCHED_OTHER);
}

TEST(Realtime, RefusesACpuThatDoesNotExist) {
  const long n = sysconf(_SC_NPROCESSORS_CONF);
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof(before), &before), 0);
  for (const int cpu : {static_cast<int>(n), static_cast<int>(n) + 7, -1, CPU_SETSIZE + 1}) {
    RealtimeConfig c;
    c.cpus = {0, cpu};
    const auto r = apply_realtime(c);
    ASSERT_FALSE(r.has_value()) << cpu;
    EXPECT_EQ(r.error().kind, RealtimeError::Kind::kUnknownCpu);
    EXPECT_NE(r.error().message.find("cpu " + std::to_string(cpu)), std::string::npos)
        << r.error().message;
  }
  cpu_set_t after;
  ASSERT_EQ(sched_getaffinity(0, sizeof(after), &after), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));  // nothing was applied
}

TEST(Realtime, RefusesAPrefaultLargerThanTheStack) {
  RealtimeConfig c;
  c.prefault_stack_bytes = std::size_t{1} << 30;  // 1 GiB: larger than any thread's stack
  const auto r = apply_realtime(c);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().kind, RealtimeError::Kind::kBadStackSize);
}

TEST(Realtime, RefusesAPrefaultSoLargeThatAddingTheMarginsWrapsAround) {
  RealtimeConfig c;
  c.prefault_stack_bytes = std::numeric_limits<std::size_t>::max() - 1;
  const auto r = apply_realtime(c);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().kind, RealtimeError::Kind::kBadStackSize);
}

TEST(Realtime, AnEmptyConfigChangesNothing) {
  const auto r = apply_realtime(RealtimeConfig{});
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->fifo_applied);
  EXPECT_FALSE(r->memory_locked);
  EXPECT_FALSE(r->affinity_applied);
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_EQ(r->summary(), "SCHED_OTHER");
}

/// Resident pages of [lo, hi) (page-aligned inside).
std::size_t resident_pages(std::uintptr_t lo, std::uintptr_t hi) {
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  lo = (lo + page - 1) & ~(page - 1);
  hi &= ~(page - 1);
  std::vector<unsigned char> vec((hi - lo) / page);
  if (mincore(reinterpret_cast<void*>(lo), hi - lo, vec.data()) != 0) {
    return 0;
  }
  std::size_t n = 0;
  for (const unsigned char v : vec) {
    n += v & 1U;
  }
  return n;
}

TEST(Realtime, PrefaultTouchesTheStack) {
  // A fresh thread: its stack below the first few frames has never been touched.
  constexpr std::size_t kBytes = 1 << 20;
  std::size_t before = 0;
  std::size_t after = 0;
  std::size_t pages = 0;
  std::size_t touched = 0;
  std::thread t([&] {
    volatile unsigned char here = 0;
    const auto top = reinterpret_cast<std::uintptr_t>(&here) - 16 * 1024;
    const std::uintptr_t bottom = top - (kBytes - 64 * 1024);
    pages = (top - bottom) / static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) - 1;
    before = resident_pages(bottom, top);
    touched = prefault_stack(kBytes);
    after = resident_pages(bottom, top);
  });
  t.join();
  EXPECT_EQ(touched, kBytes);
  EXPECT_LT(before, pages / 2);  // the region really was untouched
  EXPECT_GE(after, pages);       // every page of it is resident now
}

TEST(Realtime, WhatIsReportedAppliedIsInForce) {
  // In a fresh thread, so that the test process keeps its own policy and affinity.
  RealtimeConfig c;
  c.fifo_priority = 10;
  c.cpus = {0};
  c.prefault_stack_bytes = 256 * 1024;
  bool consistent = false;
  std::string summary;
  std::thread t([&] {
    const auto r = apply_realtime(c);
    if (!r.has_value()) {
      return;
    }
    summary = r->summary();
    int policy = -1;
    sched_param p{};
    pthread_getschedparam(pthread_self(), &policy, &p);
    cpu_set_t set;
    sched_getaffinity(0, sizeof(set), &set);
    const bool fifo_ok = r->fifo_applied ? (policy == SCHED_FIFO && p.sched_priority == 10)
                                         : (policy == SCHED_OTHER && !r->warnings.empty());
    const bool cpu_ok = r->affinity_applied && CPU_COUNT(&set) == 1 && CPU_ISSET(0, &set);
    consistent = fifo_ok && cpu_ok && r->prefaulted_stack_bytes == c.prefault_stack_bytes;
  });
  t.join();
  EXPECT_TRUE(consistent) << summary;
}

/// Exit codes of the child process below.
constexpr int kChildOk = 0;
constexpr int kChildSkip = 77;

int drop_rights_and_apply() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &header, data) != 0) {
    return kChildSkip;
  }
  for (const int cap : {CAP_SYS_NICE, CAP_IPC_LOCK}) {
    data[cap / 32].effective &= ~(1U << (cap % 32));
    data[cap / 32].permitted &= ~(1U << (cap % 32));
  }
  const rlimit zero{0, 0};
  if (syscall(SYS_capset, &header, data) != 0 || setrlimit(RLIMIT_RTPRIO, &zero) != 0 ||
      setrlimit(RLIMIT_MEMLOCK, &zero) != 0) {
    return kChildSkip;
  }
  sched_param p{};
  p.sched_priority = 10;
  if (sched_setscheduler(0, SCHED_FIFO, &p) == 0 || errno != EPERM) {
    return kChildSkip;  // the rights could not be taken away here
  }
  RealtimeConfig c;
  c.fifo_priority = 10;
  c.lock_memory = true;
  const auto r = apply_realtime(c);
  if (!r.has_value()) {
    return 1;
  }
  if (r->fifo_applied || r->memory_locked || r->warnings.size() != 2) {
    return 2;
  }
  if (r->warnings[0].find("mlockall") == std::string::npos ||
      r->warnings[1].find("SCHED_FIFO") == std::string::npos ||
      r->warnings[1].find("CAP_SYS_NICE") == std::string::npos) {
    return 3;
  }
  return current_policy() == SCHED_OTHER ? kChildOk : 4;
}

TEST(Realtime, WithoutTheRightsItWarnsAndStillRuns) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    _exit(drop_rights_and_apply());
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == kChildSkip) {
    GTEST_SKIP() << "could not drop CAP_SYS_NICE / CAP_IPC_LOCK here";
  }
  EXPECT_EQ(WEXITSTATUS(status), kChildOk);
}

TEST(Realtime, MemoryLockIsReportedAsTheKernelSeesIt) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    RealtimeConfig c;
    c.lock_memory = true;
    const auto r = apply_realtime(c);
    std::ifstream status("/proc/self/status");
    std::string line;
    long locked_kb = -1;
    while (std::getline(status, line)) {
      if (line.rfind("VmLck:", 0) == 0) {
        locked_kb = std::stol(line.substr(6));
      }
    }
    const bool ok = r.has_value() && (r->memory_locked ? locked_kb > 0 : !r->warnings.empty());
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
