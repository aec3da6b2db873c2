#include "gimbal/platform/linux/sysfs_counter.hpp"

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>
#include <utility>

namespace gimbal::platform::counter {
namespace {

// Reads a small sysfs attribute; the trailing newline is removed. false when unreadable.
bool read_attribute(const std::string& path, std::string& out) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return false;
  }
  std::array<char, 128> buf{};
  const ssize_t n = ::read(fd, buf.data(), buf.size() - 1);
  ::close(fd);
  if (n < 0) {
    return false;
  }
  out.assign(buf.data(), static_cast<std::size_t>(n));
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) {
    out.pop_back();
  }
  return true;
}

bool parse_u64(const char* s, std::uint64_t& value) {
  if (*s < '0' || *s > '9') {
    return false;
  }
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  while (*end == '\n' || *end == ' ') {
    ++end;
  }
  if (errno != 0 || *end != '\0') {
    return false;
  }
  value = v;
  return true;
}

}  // namespace

SysfsCounter::SysfsCounter(SysfsCounterConfig config) : config_(std::move(config)) {}

SysfsCounter::~SysfsCounter() { close(); }

std::string SysfsCounter::count_dir() const {
  return config_.root + "/counter" + std::to_string(config_.device) + "/count" +
         std::to_string(config_.count);
}

hal::Status SysfsCounter::fail(hal::Error e, std::string what) {
  message_ = "counter: " + std::move(what);
  close();
  return std::unexpected(e);
}

hal::Status SysfsCounter::open() {
  close();
  message_.clear();
  const std::string dir = count_dir();
  const std::string count_path = dir + "/count";
  fd_ = ::open(count_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    return fail(hal::Error::kUnavailable,
                "cannot open '" + count_path + "': " + std::strerror(errno));
  }
  std::string function;
  if (!config_.expected_function.empty() && read_attribute(dir + "/function", function) &&
      function != config_.expected_function) {
    return fail(hal::Error::kNotConfigured, "'" + dir + "/function' is '" + function +
                                                "', expected '" + config_.expected_function + "'");
  }
  std::string ceiling;
  modulus_ = std::uint64_t{1} << 32;
  if (read_attribute(dir + "/ceiling", ceiling)) {
    std::uint64_t c = 0;
    if (!parse_u64(ceiling.c_str(), c) || c == ~std::uint64_t{0}) {
      return fail(hal::Error::kIo, "cannot parse '" + dir + "/ceiling': '" + ceiling + "'");
    }
    modulus_ = c + 1U;
  }
  return {};
}

void SysfsCounter::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

gimbal::Result<std::uint64_t, hal::Error> SysfsCounter::read_count() {
  if (fd_ < 0) {
    return std::unexpected(hal::Error::kNotConfigured);
  }
  std::array<char, 32> buf{};
  const ssize_t n = ::pread(fd_, buf.data(), buf.size() - 1, 0);
  std::uint64_t value = 0;
  if (n <= 0 || !parse_u64(buf.data(), value)) {
    ++read_errors_;
    return std::unexpected(hal::Error::kIo);
  }
  return value;
}

}  // namespace gimbal::platform::counter
