// The sd_notify(3) protocol, by hand: one datagram per message to the AF_UNIX socket that
// systemd names in $NOTIFY_SOCKET (no libsystemd, so the cross build needs no arm64 copy).
//
// Contract:
// - The socket address is a path ("/run/systemd/notify") or, when it starts with '@', an
//   abstract name (the '@' becomes the leading NUL; the address length covers the name only,
//   no trailing NUL, as systemd binds it). An unset or empty NOTIFY_SOCKET disables the
//   notifier: every send() then succeeds without doing anything, as sd_notify() returns 0
//   outside systemd. Any other form (relative path, "vsock:...") or a name longer than
//   sun_path is kInvalidArgument from open(), with error_message() saying why.
// - open() creates one SOCK_DGRAM | SOCK_CLOEXEC socket (not connected: systemd may recreate
//   its socket across a daemon-reexec). send() is one sendto(MSG_DONTWAIT | MSG_NOSIGNAL):
//   it never blocks the caller. A full queue (EAGAIN) is kWouldBlock, a missing socket
//   (ENOENT, ECONNREFUSED) kUnavailable, anything else kIo; error_message() names the socket
//   and the errno. The success path allocates nothing.
// - Messages are newline-separated KEY=VALUE assignments ("READY=1\nSTATUS=running").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gimbal/hal/status.hpp"

namespace gimbal::platform::linux_os {

class SdNotifier {
 public:
  /// An address as $NOTIFY_SOCKET gives it; "" disables the notifier.
  explicit SdNotifier(std::string address);
  ~SdNotifier();
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;
  SdNotifier(SdNotifier&& other) noexcept;
  SdNotifier& operator=(SdNotifier&& other) noexcept;

  /// NOTIFY_SOCKET from the environment (unset: disabled).
  [[nodiscard]] static SdNotifier from_environment();

  [[nodiscard]] bool enabled() const { return !address_.empty(); }
  [[nodiscard]] const std::string& address() const { return address_; }
  /// Creates the socket (no-op when disabled or already open).
  [[nodiscard]] hal::Status open();
  /// Sends one message (opens first if needed); no-op success when disabled.
  [[nodiscard]] hal::Status send(std::string_view message);
  /// Why the last call failed, naming the socket ("" when none).
  [[nodiscard]] const std::string& error_message() const { return error_message_; }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::uint64_t failed() const { return failed_; }

 private:
  hal::Status fail(hal::Error error, const char* what, int err);
  void close();

  std::string address_;
  int fd_ = -1;
  std::string error_message_;
  std::uint64_t sent_ = 0;
  std::uint64_t failed_ = 0;
};

/// WATCHDOG_USEC as sd_watchdog_enabled(3) reads it: the watchdog period in microseconds, or
/// nullopt when the watchdog is off for this process (unset, empty, 0, not a decimal number,
/// or WATCHDOG_PID set and naming another process). Pure: the caller passes the variables
/// (nullptr for unset) and its pid.
[[nodiscard]] std::optional<std::uint64_t> watchdog_usec_from(const char* watchdog_usec,
                                                              const char* watchdog_pid,
                                                              long self_pid);
/// The same from this process's environment.
[[nodiscard]] std::optional<std::uint64_t> watchdog_usec_from_environment();

}  // namespace gimbal::platform::linux_os
