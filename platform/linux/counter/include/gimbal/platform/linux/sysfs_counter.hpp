// One count of a hardware quadrature counter (eQEP, STM32 timer encoder mode, Intel QEP...)
// through the Linux counter subsystem's sysfs:
//   <root>/counter<device>/count<count>/count      the count, decimal
//   <root>/counter<device>/count<count>/function   e.g. "quadrature x4" (checked when present)
//   <root>/counter<device>/count<count>/ceiling    the count wraps from ceiling to 0 (optional)
// root is /sys/bus/counter/devices on a board and a temporary folder in the tests.
//
// Contract:
// - open(): kUnavailable when the count file cannot be opened (message() names the path);
//   kNotConfigured when function exists and is not expected_function (the device tree or a
//   write to function must select the x4 mode first); kIo when ceiling cannot be parsed.
// - read_count(): the current count (one pread of the kept-open file: no blocking beyond the
//   sysfs read). kNotConfigured before open(), kIo for unreadable or malformed content.
// - modulus() is ceiling + 1 (2^32 when no ceiling file): feed successive counts to
//   drivers/encoder counter_delta() and counts_to_angle_rad().
#pragma once

#include <cstdint>
#include <expected>
#include <string>

#include "gimbal/hal/status.hpp"

namespace gimbal::platform::counter {

struct SysfsCounterConfig {
  std::string root = "/sys/bus/counter/devices";
  unsigned device = 0;
  unsigned count = 0;
  std::string expected_function = "quadrature x4";  ///< empty: do not check
};

class SysfsCounter {
 public:
  explicit SysfsCounter(SysfsCounterConfig config);
  ~SysfsCounter();
  SysfsCounter(const SysfsCounter&) = delete;
  SysfsCounter& operator=(const SysfsCounter&) = delete;

  [[nodiscard]] hal::Status open();
  void close();
  [[nodiscard]] gimbal::Result<std::uint64_t, hal::Error> read_count();
  [[nodiscard]] std::uint64_t modulus() const { return modulus_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  /// <root>/counter<device>/count<count>
  [[nodiscard]] std::string count_dir() const;
  [[nodiscard]] std::uint64_t read_errors() const { return read_errors_; }

 private:
  hal::Status fail(hal::Error e, std::string what);

  SysfsCounterConfig config_;
  int fd_ = -1;
  std::uint64_t modulus_ = std::uint64_t{1} << 32;
  std::uint64_t read_errors_ = 0;
  std::string message_;
};

}  // namespace gimbal::platform::counter
