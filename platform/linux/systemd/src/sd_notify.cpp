// sd_notify by hand: sockaddr_un from $NOTIFY_SOCKET, one sendto per message.
#include "gimbal/platform/linux/sd_notify.hpp"

#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>
#include <utility>

namespace gimbal::platform::linux_os {
namespace {

std::optional<std::uint64_t> parse_decimal(const char* text) {
  if (text == nullptr || *text == '\0') {
    return std::nullopt;
  }
  const std::string_view s(text);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size()) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

SdNotifier::SdNotifier(std::string address) : address_(std::move(address)) {}

SdNotifier::~SdNotifier() { close(); }

SdNotifier::SdNotifier(SdNotifier&& other) noexcept
    : address_(std::move(other.address_)),
      fd_(std::exchange(other.fd_, -1)),
      error_message_(std::move(other.error_message_)),
      sent_(other.sent_),
      failed_(other.failed_) {}

SdNotifier& SdNotifier::operator=(SdNotifier&& other) noexcept {
  if (this != &other) {
    close();
    address_ = std::move(other.address_);
    fd_ = std::exchange(other.fd_, -1);
    error_message_ = std::move(other.error_message_);
    sent_ = other.sent_;
    failed_ = other.failed_;
  }
  return *this;
}

SdNotifier SdNotifier::from_environment() {
  const char* a = std::getenv("NOTIFY_SOCKET");  // NOLINT(concurrency-mt-unsafe): start-up
  return SdNotifier(a != nullptr ? a : "");
}

void SdNotifier::close() {
  if (fd_ >= 0) {
    (void)::close(fd_);
    fd_ = -1;
  }
}

hal::Status SdNotifier::fail(hal::Error error, const char* what, int err) {
  ++failed_;
  error_message_ = "sd_notify '" + address_ + "': " + what;
  if (err != 0) {
    error_message_ += ": ";
    error_message_ += std::strerror(err);
  }
  return std::unexpected(error);
}

hal::Status SdNotifier::open() {
  if (!enabled() || fd_ >= 0) {
    return {};
  }
  if (address_.front() != '/' && address_.front() != '@') {
    return fail(hal::Error::kInvalidArgument,
                "not an absolute path or an abstract name ('@...'): unsupported", 0);
  }
  if (address_.size() > sizeof(sockaddr_un::sun_path) - (address_.front() == '/' ? 1 : 0)) {
    return fail(hal::Error::kInvalidArgument, "name longer than sun_path", 0);
  }
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    return fail(hal::Error::kUnavailable, "socket(AF_UNIX, SOCK_DGRAM)", errno);
  }
  return {};
}

hal::Status SdNotifier::send(std::string_view message) {
  if (!enabled()) {
    return {};
  }
  if (hal::Status s = open(); !s) {
    return s;
  }
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::memcpy(sa.sun_path, address_.data(), address_.size());
  if (address_.front() == '@') {
    sa.sun_path[0] = '\0';
  }
  // Abstract: exactly the name's bytes; path: the name and its NUL.
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size() +
                                          (address_.front() == '/' ? 1 : 0));
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the sockets API
  const auto* addr = reinterpret_cast<const sockaddr*>(&sa);
  if (::sendto(fd_, message.data(), message.size(), MSG_DONTWAIT | MSG_NOSIGNAL, addr, len) !=
      static_cast<ssize_t>(message.size())) {
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK) {
      return fail(hal::Error::kWouldBlock, "sendto: queue full", err);
    }
    if (err == ENOENT || err == ECONNREFUSED) {
      return fail(hal::Error::kUnavailable, "sendto", err);
    }
    return fail(hal::Error::kIo, "sendto", err);
  }
  ++sent_;
  return {};
}

std::optional<std::uint64_t> watchdog_usec_from(const char* watchdog_usec, const char* watchdog_pid,
                                                long self_pid) {
  if (watchdog_pid != nullptr && *watchdog_pid != '\0') {
    const std::optional<std::uint64_t> pid = parse_decimal(watchdog_pid);
    if (!pid || self_pid < 0 || *pid != static_cast<std::uint64_t>(self_pid)) {
      return std::nullopt;
    }
  }
  const std::optional<std::uint64_t> usec = parse_decimal(watchdog_usec);
  if (!usec || *usec == 0) {
    return std::nullopt;
  }
  return usec;
}

std::optional<std::uint64_t> watchdog_usec_from_environment() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): read once at start-up
  return watchdog_usec_from(std::getenv("WATCHDOG_USEC"), std::getenv("WATCHDOG_PID"),
                            static_cast<long>(::getpid()));
}

}  // namespace gimbal::platform::linux_os
