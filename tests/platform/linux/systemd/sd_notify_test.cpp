// SdNotifier: the datagrams on a path and an abstract socket, the environment, the errors;
// watchdog_usec_from() as sd_watchdog_enabled(3) reads WATCHDOG_USEC / WATCHDOG_PID.
#include "gimbal/platform/linux/sd_notify.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <unistd.h>

#include "notify_socket.hpp"

namespace gimbal::platform::linux_os {
namespace {

using test::NotifySocket;

TEST(SdNotifier, SendsOneDatagramPerMessageToAPathSocket) {
  NotifySocket sock(false);
  ASSERT_TRUE(sock.bound()) << sock.name();
  SdNotifier n(sock.name());
  ASSERT_TRUE(n.enabled());
  ASSERT_TRUE(n.send("READY=1\nSTATUS=running")) << n.error_message();
  ASSERT_TRUE(n.send("WATCHDOG=1")) << n.error_message();
  EXPECT_EQ(sock.take(), "READY=1\nSTATUS=running");
  EXPECT_EQ(sock.take(), "WATCHDOG=1");
  EXPECT_EQ(sock.take(), std::nullopt);
  EXPECT_EQ(n.sent(), 2U);
  EXPECT_EQ(n.failed(), 0U);
}

TEST(SdNotifier, AtSignMeansAnAbstractSocket) {
  NotifySocket sock(true);
  ASSERT_TRUE(sock.bound()) << sock.name();
  SdNotifier n(sock.name());
  ASSERT_TRUE(n.send("READY=1")) << n.error_message();
  EXPECT_EQ(sock.take(), "READY=1");
}

TEST(SdNotifier, ReadsNotifySocketFromTheEnvironment) {
  NotifySocket sock(true);
  ASSERT_TRUE(sock.bound());
  ASSERT_EQ(::setenv("NOTIFY_SOCKET", sock.name().c_str(), 1), 0);
  SdNotifier n = SdNotifier::from_environment();
  ASSERT_EQ(::unsetenv("NOTIFY_SOCKET"), 0);
  EXPECT_EQ(n.address(), sock.name());
  ASSERT_TRUE(n.send("STOPPING=1"));
  EXPECT_EQ(sock.take(), "STOPPING=1");
}

TEST(SdNotifier, WithoutNotifySocketEverySendIsANoOpSuccess) {
  ASSERT_EQ(::unsetenv("NOTIFY_SOCKET"), 0);
  SdNotifier n = SdNotifier::from_environment();
  EXPECT_FALSE(n.enabled());
  EXPECT_TRUE(n.send("READY=1"));
  EXPECT_EQ(n.sent(), 0U);
}

TEST(SdNotifier, MissingSocketIsUnavailableAndNamed) {
  SdNotifier n("/nonexistent-gimbal-dir/notify");
  const hal::Status s = n.send("READY=1");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), hal::Error::kUnavailable);
  EXPECT_NE(n.error_message().find("/nonexistent-gimbal-dir/notify"), std::string::npos)
      << n.error_message();
  EXPECT_EQ(n.failed(), 1U);
}

TEST(SdNotifier, RelativeOrOverlongAddressesAreRefused) {
  SdNotifier rel("run/notify");
  ASSERT_FALSE(rel.open());
  EXPECT_NE(rel.error_message().find("run/notify"), std::string::npos);
  SdNotifier vsock("vsock:2:1234");
  EXPECT_FALSE(vsock.send("READY=1"));
  SdNotifier longer("/" + std::string(200, 'x'));
  const hal::Status s = longer.open();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), hal::Error::kInvalidArgument);
  EXPECT_NE(longer.error_message().find("sun_path"), std::string::npos);
}

TEST(WatchdogUsec, ReadLikeSdWatchdogEnabled) {
  EXPECT_EQ(watchdog_usec_from("2000000", nullptr, 42), 2'000'000U);
  EXPECT_EQ(watchdog_usec_from("2000000", "42", 42), 2'000'000U);
  EXPECT_EQ(watchdog_usec_from("2000000", "", 42), 2'000'000U);
  EXPECT_EQ(watchdog_usec_from("2000000", "43", 42), std::nullopt);  // another process's
  EXPECT_EQ(watchdog_usec_from("2000000", "4x", 42), std::nullopt);
  EXPECT_EQ(watchdog_usec_from(nullptr, nullptr, 42), std::nullopt);
  EXPECT_EQ(watchdog_usec_from("", nullptr, 42), std::nullopt);
  EXPECT_EQ(watchdog_usec_from("0", nullptr, 42), std::nullopt);
  EXPECT_EQ(watchdog_usec_from("-5", nullptr, 42), std::nullopt);
  EXPECT_EQ(watchdog_usec_from("1.5", nullptr, 42), std::nullopt);
}

TEST(WatchdogUsec, FromThisProcessEnvironment) {
  ASSERT_EQ(::setenv("WATCHDOG_USEC", "500000", 1), 0);
  ASSERT_EQ(::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1), 0);
  EXPECT_EQ(watchdog_usec_from_environment(), 500'000U);
  ASSERT_EQ(::setenv("WATCHDOG_PID", "1", 1), 0);
  EXPECT_EQ(watchdog_usec_from_environment(), std::nullopt);
  ASSERT_EQ(::unsetenv("WATCHDOG_PID"), 0);
  ASSERT_EQ(::unsetenv("WATCHDOG_USEC"), 0);
  EXPECT_EQ(watchdog_usec_from_environment(), std::nullopt);
}

}  // namespace
}  // namespace gimbal::platform::linux_os
