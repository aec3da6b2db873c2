// One SPI device (one chip select) on a bus: full-duplex transfer of a frame.
//
// Contract:
// - configure() sets the SPI mode (0..3: CPOL, CPHA), the clock (Hz, > 0) and the word size
//   (8 bits); the platform keeps them for every later transfer. kInvalidArgument for a mode
//   above 3, a zero clock or a word size other than 8.
// - transfer(tx, rx) clocks tx.size() bytes out and the same number in, with chip select
//   asserted for the whole frame. tx and rx have the same size, 1..kMaxFrameBytes, else
//   kInvalidArgument; before a successful configure(), kNotConfigured. It completes before it
//   returns (a DTG frame at 4 MHz is a few microseconds); a bus failure is kIo.
// - Counters: transfers done and failed, for the health monitor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

struct SpiConfig {
  std::uint8_t mode = 0;
  std::uint32_t clock_hz = 1'000'000;
  std::uint8_t bits_per_word = 8;
};

struct SpiCounters {
  std::uint64_t transfers = 0;
  std::uint64_t failed = 0;
};

class SpiDevice {
 public:
  static constexpr std::size_t kMaxFrameBytes = 64;

  virtual ~SpiDevice() = default;

  [[nodiscard]] Status configure(const SpiConfig& config) {
    if (config.mode > 3 || config.clock_hz == 0 || config.bits_per_word != 8) {
      return std::unexpected(Error::kInvalidArgument);
    }
    Status s = DoConfigure(config);
    configured_ = s.has_value();
    return s;
  }

  [[nodiscard]] Status transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
    if (tx.size() != rx.size() || tx.empty() || tx.size() > kMaxFrameBytes) {
      return std::unexpected(Error::kInvalidArgument);
    }
    if (!configured_) {
      return std::unexpected(Error::kNotConfigured);
    }
    Status s = DoTransfer(tx, rx);
    ++(s ? counters_.transfers : counters_.failed);
    return s;
  }

  [[nodiscard]] const SpiCounters& counters() const { return counters_; }

 private:
  virtual Status DoConfigure(const SpiConfig& config) = 0;
  virtual Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) = 0;

  SpiCounters counters_{};
  bool configured_ = false;
};

}  // namespace gimbal::hal
