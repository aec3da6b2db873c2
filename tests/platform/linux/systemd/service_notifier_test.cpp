// ServiceNotifier: READY, WATCHDOG=1 at half of WATCHDOG_USEC from injected times, the end of
// the feeding on a fatal fault, the retry after a failed send. No sleeps: every time is given.
#include "gimbal/platform/linux/service_notifier.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "notify_socket.hpp"

namespace gimbal::platform::linux_os {
namespace {

using test::NotifySocket;

constexpr std::uint64_t kWatchdogUsec = 1'000'000;  // WatchdogSec=1
constexpr std::uint64_t kHalfNs = 500'000'000;
constexpr std::uint64_t kT0 = 7'000'000'000;  // any monotonic time

TEST(WatchdogSchedule, DueAtOnceThenEveryHalfOfWatchdogUsec) {
  WatchdogSchedule s(kWatchdogUsec);
  ASSERT_TRUE(s.enabled());
  EXPECT_EQ(s.interval_ns(), kHalfNs);
  EXPECT_TRUE(s.due(kT0));
  s.fed(kT0);
  EXPECT_FALSE(s.due(kT0));
  EXPECT_FALSE(s.due(kT0 + kHalfNs - 1));
  EXPECT_TRUE(s.due(kT0 + kHalfNs));
  s.failed(kT0 + kHalfNs);
  EXPECT_FALSE(s.due(kT0 + kHalfNs + s.retry_ns() - 1));
  EXPECT_TRUE(s.due(kT0 + kHalfNs + s.retry_ns()));
}

TEST(WatchdogSchedule, DisabledWithoutWatchdogUsec) {
  WatchdogSchedule s(std::nullopt);
  EXPECT_FALSE(s.enabled());
  EXPECT_FALSE(s.due(kT0));
}

TEST(ServiceNotifier, ReadyThenWatchdogAtHalfTheIntervalWhileHealthy) {
  NotifySocket sock(true);
  ASSERT_TRUE(sock.bound());
  ServiceNotifier n(SdNotifier(sock.name()), kWatchdogUsec);
  ASSERT_TRUE(n.ready("running, inner 2000 Hz")) << n.error_message();
  EXPECT_EQ(sock.take(), "READY=1\nSTATUS=running, inner 2000 Hz");
  // Ticks every 0.5 ms for 2 s of injected time: WATCHDOG=1 at 0, 0.5, 1.0, 1.5 s.
  int received = 0;
  for (std::uint64_t t = kT0; t < kT0 + 4 * kHalfNs; t += 500'000) {
    n.after_tick(t, true, nullptr);
    if (auto m = sock.take()) {
      EXPECT_EQ(*m, "WATCHDOG=1");
      EXPECT_EQ((t - kT0) % kHalfNs, 0U) << "sent at " << t - kT0 << " ns";
      ++received;
    }
  }
  EXPECT_EQ(received, 4);
  EXPECT_EQ(n.watchdog_sent(), 4U);
  EXPECT_TRUE(n.feeding());
  ASSERT_TRUE(n.stopping());
  EXPECT_EQ(sock.take(), "STOPPING=1");
}

TEST(ServiceNotifier, LoopThatStopsTickingStopsFeeding) {
  NotifySocket sock(true);
  ASSERT_TRUE(sock.bound());
  ServiceNotifier n(SdNotifier(sock.name()), kWatchdogUsec);
  n.after_tick(kT0, true, nullptr);
  EXPECT_EQ(sock.take(), "WATCHDOG=1");
  // The loop is stuck for 3 s: no after_tick, nothing sent; the next tick feeds once, not
  // once per missed interval.
  EXPECT_EQ(sock.take(), std::nullopt);
  n.after_tick(kT0 + 6 * kHalfNs, true, nullptr);
  EXPECT_EQ(sock.take(), "WATCHDOG=1");
  EXPECT_EQ(sock.take(), std::nullopt);
}

TEST(ServiceNotifier, FatalFaultSaysWhyOnceAndEndsTheFeedingForGood) {
  NotifySocket sock(true);
  ASSERT_TRUE(sock.bound());
  ServiceNotifier n(SdNotifier(sock.name()), kWatchdogUsec);
  n.after_tick(kT0, true, nullptr);
  EXPECT_EQ(sock.take(), "WATCHDOG=1");
  n.after_tick(kT0 + 1000, false, "DTG invalid 10 consecutive samples");
  EXPECT_EQ(sock.take(),
            "STATUS=fatal: DTG invalid 10 consecutive samples; watchdog no longer fed");
  EXPECT_FALSE(n.feeding());
  for (std::uint64_t k = 1; k <= 10; ++k) {
    n.after_tick(kT0 + k * kHalfNs, true, nullptr);  // even if the cause went away
  }
  EXPECT_EQ(sock.take(), std::nullopt);
  EXPECT_EQ(n.watchdog_sent(), 1U);
}

TEST(ServiceNotifier, FailedSendIsRetriedATenthOfTheIntervalLaterNotEveryTick) {
  ServiceNotifier n(SdNotifier("/nonexistent-gimbal-dir/notify"), kWatchdogUsec);
  n.after_tick(kT0, true, nullptr);
  EXPECT_EQ(n.notifier().failed(), 1U);
  for (std::uint64_t t = kT0 + 500'000; t < kT0 + kHalfNs / 10; t += 500'000) {
    n.after_tick(t, true, nullptr);
  }
  EXPECT_EQ(n.notifier().failed(), 1U);
  n.after_tick(kT0 + kHalfNs / 10, true, nullptr);
  EXPECT_EQ(n.notifier().failed(), 2U);
  EXPECT_NE(n.error_message().find("/nonexistent-gimbal-dir/notify"), std::string::npos);
  EXPECT_EQ(n.watchdog_sent(), 0U);
}

TEST(ServiceNotifier, WithoutWatchdogUsecOnlyReadyAndStopping) {
  NotifySocket sock(false);
  ASSERT_TRUE(sock.bound());
  ServiceNotifier n(SdNotifier(sock.name()), std::nullopt);
  ASSERT_TRUE(n.ready("running"));
  EXPECT_EQ(sock.take(), "READY=1\nSTATUS=running");
  n.after_tick(kT0, true, nullptr);
  n.after_tick(kT0 + 10 * kHalfNs, true, nullptr);
  EXPECT_EQ(sock.take(), std::nullopt);
  EXPECT_FALSE(n.feeding());
}

TEST(ServiceNotifier, OutsideSystemdNothingIsSentAndNothingFails) {
  ServiceNotifier n(SdNotifier(""), kWatchdogUsec);
  EXPECT_FALSE(n.enabled());
  EXPECT_TRUE(n.ready("running"));
  n.after_tick(kT0, true, nullptr);
  EXPECT_TRUE(n.stopping());
  EXPECT_EQ(n.notifier().failed(), 0U);
  EXPECT_EQ(n.watchdog_sent(), 0U);
}

}  // namespace
}  // namespace gimbal::platform::linux_os
