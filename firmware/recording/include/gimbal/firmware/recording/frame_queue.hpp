// FrameQueue: a bounded single-producer single-consumer queue of recorded CAN frames, lock-free
// (two atomic indices), fixed capacity, no heap. The producer is the real-time thread that owns
// the CAN bus (push never blocks: a full queue drops the frame and counts it); the consumer is
// the capture writer (a thread of its own, or the lock-step loop between ticks).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "gimbal/hal/can_bus.hpp"

namespace gimbal::fw {

enum class FrameDirection : std::uint8_t { kRx, kTx };

struct RecordedFrame {
  hal::CanFrame frame;        ///< as sent or received
  std::uint64_t time_ns = 0;  ///< receive time (rx) or the clock at send (tx)
  FrameDirection direction = FrameDirection::kRx;
};

template <std::size_t Capacity>
class FrameQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "a power of two");

 public:
  static constexpr std::size_t kCapacity = Capacity;

  /// Producer side. False (and counted in overflows()) when the queue is full.
  bool push(const RecordedFrame& f) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Capacity) {
      overflows_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (Capacity - 1)] = f;
    head_.store(head + 1, std::memory_order_release);
    pushed_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  /// Consumer side. False when empty.
  bool pop(RecordedFrame& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) {
      return false;
    }
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  [[nodiscard]] std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::uint64_t pushed() const { return pushed_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t overflows() const {
    return overflows_.load(std::memory_order_relaxed);
  }

 private:
  std::array<RecordedFrame, Capacity> slots_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
  // size_t, not uint64_t: a Cortex-M7 has no 64-bit atomics (32 bits there wrap after 24 days
  // at 2 000 frames/s; the host's 64).
  std::atomic<std::size_t> pushed_{0};
  std::atomic<std::size_t> overflows_{0};
};

/// The capacity gimbal-fw and gimbal-sim record with: 8192 frames, 0.4 s of the firmware's
/// busiest traffic (about 2 000 frames/s at the default rates) if the writer stalls.
inline constexpr std::size_t kRecordQueueCapacity = 8192;
using RecordQueue = FrameQueue<kRecordQueueCapacity>;

}  // namespace gimbal::fw
