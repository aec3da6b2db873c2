// PWM sysfs adapter: export, period, 50%-centred duty, enable.
#include "gimbal/platform/linux/pwm_torque_output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

namespace gimbal::platform::linux_os {
namespace {

bool is_dir(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// "<value>\n" into buf; returns the length.
std::size_t format_u64(std::uint64_t value, std::array<char, 24>& buf) {
  std::array<char, 24> rev{};
  std::size_t n = 0;
  do {
    rev[n++] = static_cast<char>('0' + value % 10U);
    value /= 10U;
  } while (value != 0U);
  for (std::size_t i = 0; i < n; ++i) {
    buf[i] = rev[n - 1 - i];
  }
  buf[n] = '\n';
  return n + 1;
}

}  // namespace

std::uint64_t duty_ns_for(double tau_N_m, const PwmChannelConfig& ch) {
  const double sign = ch.inverted ? -1.0 : 1.0;
  const double fraction = std::clamp(0.5 + 0.5 * sign * tau_N_m / ch.full_scale_N_m, 0.0, 1.0);
  const auto period = static_cast<double>(ch.period_ns);
  return static_cast<std::uint64_t>(std::llround(fraction * period));
}

PwmTorqueOutput::PwmTorqueOutput(PwmTorqueConfig config) : config_(std::move(config)) {
  channels_[0].config = config_.azimuth;
  channels_[1].config = config_.elevation;
}

PwmTorqueOutput::~PwmTorqueOutput() {
  if (is_open()) {
    (void)DoEnable(false);
  }
  close();
}

void PwmTorqueOutput::close() {
  for (Channel& ch : channels_) {
    for (int* fd : {&ch.duty_fd, &ch.enable_fd}) {
      if (*fd >= 0) {
        (void)::close(*fd);
        *fd = -1;
      }
    }
  }
}

hal::Status PwmTorqueOutput::fail(hal::Error error, const std::string& what, int err) {
  error_message_ = "pwm: " + what;
  if (err != 0) {
    error_message_ += ": ";
    error_message_ += std::strerror(err);
  }
  return std::unexpected(error);
}

hal::Status PwmTorqueOutput::write_fd(int fd, std::uint64_t value, const std::string& what) {
  std::array<char, 24> buf{};
  const std::size_t n = format_u64(value, buf);
  if (::pwrite(fd, buf.data(), n, 0) != static_cast<ssize_t>(n)) {
    const int err = errno;
    return fail(hal::Error::kIo, "write " + what, err);
  }
  return {};
}

hal::Status PwmTorqueOutput::write_file(const std::string& path, std::uint64_t value) {
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg): POSIX open
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return fail(hal::Error::kIo, "open " + path, err);
  }
  hal::Status s = write_fd(fd, value, path);
  (void)::close(fd);
  return s;
}

hal::Status PwmTorqueOutput::open_channel(Channel& ch) {
  const PwmChannelConfig& c = ch.config;
  if (c.period_ns == 0U || !(c.full_scale_N_m > 0.0) || !std::isfinite(c.full_scale_N_m)) {
    return fail(hal::Error::kInvalidArgument, "period_ns and full_scale_N_m must be > 0", 0);
  }
  const std::string chip = config_.sysfs_root + "/pwmchip" + std::to_string(c.chip);
  if (!is_dir(chip)) {
    const int err = errno;
    return fail(hal::Error::kUnavailable, "no PWM chip " + chip, err);
  }
  ch.dir = chip + "/pwm" + std::to_string(c.channel);
  if (!is_dir(ch.dir)) {
    if (hal::Status s = write_file(chip + "/export", c.channel); !s) {
      return s;
    }
    if (!is_dir(ch.dir)) {
      return fail(hal::Error::kUnavailable, "export did not create " + ch.dir, 0);
    }
  }
  // duty 0 first: the kernel refuses a period below the current duty cycle.
  const std::string duty_path = ch.dir + "/duty_cycle";
  const std::string enable_path = ch.dir + "/enable";
  if (hal::Status s = write_file(enable_path, 0); !s) {
    return s;
  }
  if (hal::Status s = write_file(duty_path, 0); !s) {
    return s;
  }
  if (hal::Status s = write_file(ch.dir + "/period", c.period_ns); !s) {
    return s;
  }
  // NOLINTBEGIN(cppcoreguidelines-pro-type-vararg): POSIX open
  ch.duty_fd = ::open(duty_path.c_str(), O_WRONLY | O_CLOEXEC);
  ch.enable_fd = ::open(enable_path.c_str(), O_WRONLY | O_CLOEXEC);
  // NOLINTEND(cppcoreguidelines-pro-type-vararg)
  if (ch.duty_fd < 0 || ch.enable_fd < 0) {
    const int err = errno;
    return fail(hal::Error::kIo, "open " + ch.dir + "/{duty_cycle,enable}", err);
  }
  return write_fd(ch.duty_fd, duty_ns_for(0.0, c), duty_path);
}

hal::Status PwmTorqueOutput::open() {
  close();
  error_message_.clear();
  for (Channel& ch : channels_) {
    if (hal::Status s = open_channel(ch); !s) {
      close();
      return s;
    }
  }
  return {};
}

hal::Status PwmTorqueOutput::DoEnable(bool on) {
  if (!is_open()) {
    return fail(hal::Error::kUnavailable, "enable() before a successful open()", 0);
  }
  hal::Status result{};
  for (Channel& ch : channels_) {
    hal::Status s = write_fd(ch.duty_fd, duty_ns_for(0.0, ch.config), ch.dir + "/duty_cycle");
    if (s) {
      s = write_fd(ch.enable_fd, on ? 1U : 0U, ch.dir + "/enable");
    }
    if (!s && result) {
      result = s;  // keep going: disabling must reach both channels
    }
  }
  if (!result && on) {
    for (Channel& ch : channels_) {
      (void)write_fd(ch.enable_fd, 0, ch.dir + "/enable");
    }
  }
  return result;
}

hal::Status PwmTorqueOutput::DoCommand(const hal::TorqueCommand& c) {
  if (!is_open()) {
    return fail(hal::Error::kUnavailable, "command() before a successful open()", 0);
  }
  const std::array<double, 2> tau{c.tau_a_N_m, c.tau_e_N_m};
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    Channel& ch = channels_[i];
    if (hal::Status s =
            write_fd(ch.duty_fd, duty_ns_for(tau[i], ch.config), ch.dir + "/duty_cycle");
        !s) {
      for (Channel& other : channels_) {
        (void)write_fd(other.enable_fd, 0, other.dir + "/enable");
      }
      return s;
    }
  }
  return {};
}

}  // namespace gimbal::platform::linux_os
