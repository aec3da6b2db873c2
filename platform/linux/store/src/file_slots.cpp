#include "gimbal/platform/linux/file_slots.hpp"

#include <cerrno>
#include <fcntl.h>
#include <unistd.h>

namespace gimbal::platform::linux_os {

namespace {

/// Closes a descriptor when it goes out of scope.
struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) {
      ::close(fd);
    }
  }
};

}  // namespace

std::string FileSlots::slot_path(std::size_t slot) const {
  return dir_ + "/" + name_ + std::to_string(slot) + ".bin";
}

hal::Status FileSlots::fail() {
  errno_ = errno;
  return std::unexpected(hal::Error::kIo);
}

gimbal::Result<std::size_t, hal::Error> FileSlots::DoRead(std::size_t slot,
                                                          std::span<std::uint8_t> out) {
  Fd f(::open(slot_path(slot).c_str(), O_RDONLY | O_CLOEXEC));
  if (f.fd < 0) {
    if (errno == ENOENT) {
      return std::size_t{0};
    }
    errno_ = errno;
    return std::unexpected(hal::Error::kIo);
  }
  std::size_t got = 0;
  for (;;) {
    std::uint8_t extra = 0;
    const bool room = got < out.size();
    const ssize_t n =
        room ? ::read(f.fd, out.data() + got, out.size() - got) : ::read(f.fd, &extra, 1);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      errno_ = errno;
      return std::unexpected(hal::Error::kIo);
    }
    if (n == 0) {
      return got;
    }
    if (!room) {
      return std::unexpected(hal::Error::kOverflow);
    }
    got += static_cast<std::size_t>(n);
  }
}

hal::Status FileSlots::DoWrite(std::size_t slot, std::span<const std::uint8_t> data) {
  const std::string tmp = dir_ + "/" + name_ + std::to_string(slot) + ".tmp";
  {
    Fd f(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (f.fd < 0) {
      return fail();
    }
    const std::size_t keep = cut_ < data.size() ? static_cast<std::size_t>(cut_) : data.size();
    std::size_t done = 0;
    while (done < keep) {
      const ssize_t n = ::write(f.fd, data.data() + done, keep - done);
      if (n < 0) {
        if (errno == EINTR) {
          continue;
        }
        return fail();
      }
      done += static_cast<std::size_t>(n);
    }
    if (keep < data.size()) {  // the power went here: no fsync, no rename
      cut_ = 0;
      errno = EIO;
      return fail();
    }
    if (::fsync(f.fd) != 0) {
      return fail();
    }
  }
  if (::rename(tmp.c_str(), slot_path(slot).c_str()) != 0) {
    return fail();
  }
  Fd dir(::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.fd < 0 || ::fsync(dir.fd) != 0) {
    return fail();
  }
  return {};
}

}  // namespace gimbal::platform::linux_os
