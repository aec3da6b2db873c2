// A unix datagram socket the tests bind, standing in for systemd's notification socket.
#pragma once

#include <array>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace gimbal::test {

class NotifySocket {
 public:
  /// Binds a path socket in a fresh temporary folder, or an abstract one ('@' form).
  explicit NotifySocket(bool abstract) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un sa{};
    sa.sun_family = AF_UNIX;
    socklen_t len = 0;
    if (abstract) {
      name_ = "@gimbal-sd-notify-test-" + std::to_string(::getpid());
      std::memcpy(sa.sun_path, name_.data(), name_.size());
      sa.sun_path[0] = '\0';
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size());
    } else {
      std::string tmpl = "/tmp/gimbal-sd-notify-XXXXXX";
      dir_ = ::mkdtemp(tmpl.data()) != nullptr ? tmpl : "/tmp";
      name_ = dir_ + "/notify";
      std::memcpy(sa.sun_path, name_.data(), name_.size() + 1);
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size() + 1);
    }
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the sockets API
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&sa), len) == 0;
  }
  ~NotifySocket() {
    (void)::close(fd_);
    if (!dir_.empty()) {
      (void)::unlink(name_.c_str());
      (void)::rmdir(dir_.c_str());
    }
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  [[nodiscard]] bool bound() const { return bound_; }
  /// What $NOTIFY_SOCKET would hold.
  [[nodiscard]] const std::string& name() const { return name_; }
  /// The next datagram waiting, or nullopt when none is (never blocks: a unix datagram is
  /// in the receiver's queue when sendto returns).
  [[nodiscard]] std::optional<std::string> take() const {
    std::array<char, 512> buf{};
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
    if (n < 0) {
      return std::nullopt;
    }
    return std::string(buf.data(), static_cast<std::size_t>(n));
  }

 private:
  int fd_ = -1;
  bool bound_ = false;
  std::string dir_;
  std::string name_;
};

}  // namespace gimbal::test
