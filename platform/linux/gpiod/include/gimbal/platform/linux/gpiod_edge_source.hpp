// hal::GpioEdgeSource on Linux GPIO character devices through libgpiod 1.6 (v1 uAPI).
//
// Contract (beyond hal/gpio_edges.hpp):
// - open() requests every configured line (chip by name, path or number, as
//   gpiod_chip_open_lookup() takes it; offset on that chip) for both-edge events. A chip that
//   cannot be opened, a missing line or a line that is busy: kUnavailable, with message()
//   naming the chip and the offset. More than kMaxLines lines or none: kInvalidArgument.
// - read_events() never blocks: each line's queue is polled with a zero timeout and read;
//   the lines' events are merged in timestamp order. Only events stamped before the moment
//   the queues were read are returned (the rest wait for the next call), so the merged order
//   never goes back in time. Timestamps are the kernel's, CLOCK_MONOTONIC (kernel >= 5.7 for
//   the v1 uAPI; older kernels stamp CLOCK_REALTIME: check on the target).
// - overflows(): the v1 uAPI drops events silently when a line's kernel queue (16 events) is
//   full. A read that finds the queue full counts one possible overflow; events kept in our
//   own merge buffer when it is full stay in the kernel's queue (not lost, but see above).
// - Before a successful open(): kNotConfigured.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gimbal/hal/gpio_edges.hpp"
#include "gimbal/hal/status.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace gimbal::platform::gpiod {

struct GpiodLineConfig {
  std::string chip;  ///< "gpiochip0", "/dev/gpiochip0", "0" or a label
  unsigned offset = 0;
};

struct GpiodConfig {
  std::vector<GpiodLineConfig> lines;  ///< hal line i is lines[i]
  std::string consumer = "gimbal-encoder";
};

class GpiodEdgeSource final : public hal::GpioEdgeSource {
 public:
  static constexpr std::size_t kMaxLines = 32;
  static constexpr std::size_t kKernelQueue = 16;  ///< v1 uAPI per-line event FIFO
  static constexpr std::size_t kMergeCapacity = 1024;

  explicit GpiodEdgeSource(GpiodConfig config);
  ~GpiodEdgeSource() override;
  GpiodEdgeSource(const GpiodEdgeSource&) = delete;
  GpiodEdgeSource& operator=(const GpiodEdgeSource&) = delete;

  [[nodiscard]] hal::Status open();
  void close();
  [[nodiscard]] bool is_open() const { return open_; }
  /// The last error, naming the chip and offset ("" when none).
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  gimbal::Result<std::size_t, hal::Error> DoReadEvents(std::span<hal::EdgeEvent> out) override;
  gimbal::Result<bool, hal::Error> DoReadLine(std::uint8_t line) override;
  [[nodiscard]] std::uint8_t DoLineCount() const override;
  [[nodiscard]] std::uint64_t DoOverflows() const override { return overflows_; }

  hal::Status fail(hal::Error e, const std::string& what);

  GpiodConfig config_;
  std::vector<::gpiod_chip*> chips_;  ///< one per distinct chip name
  std::vector<::gpiod_line*> lines_;  ///< per hal line
  bool open_ = false;
  std::string message_;
  std::uint64_t overflows_ = 0;
  std::uint64_t last_time_ns_ = 0;
  std::array<hal::EdgeEvent, kMergeCapacity> merge_{};
  std::size_t merged_ = 0;
};

}  // namespace gimbal::platform::gpiod
