// One store write handed from a task to the platform's writer (docs/firmware/store.md, "Out of
// the loop"). A medium write can take milliseconds (an fsync, a flash-sector erase), longer than
// a tick: a task only fills the payload and asks; the writer (a low-priority thread on Linux,
// the idle loop on an MCU, the lock-step loop between ticks) writes it and leaves the result;
// the task takes the result at its next run.
//
//   task:    buffer() filled while idle()   -> request(schema, length)
//   writer:  service(store, scratch)         (writes a requested payload; nothing otherwise)
//   task:    take_result()                   -> the store's sequence number or its error
//
// The state is one atomic byte (release on each hand-over, acquire on each look), so the
// payload is read by the writer only after the task finished it and the result by the task
// only after the writer finished it. One task and one writer; neither waits for the other.
// Portable, no heap: the caller owns the payload buffer.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "gimbal/firmware/store/param_store.hpp"
#include "gimbal/hal/result.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::fw {

class PendingWrite {
 public:
  explicit PendingWrite(std::span<std::uint8_t> payload) : payload_(payload) {}
  PendingWrite(const PendingWrite&) = delete;
  PendingWrite& operator=(const PendingWrite&) = delete;

  /// No write asked for, none being written, no result waiting: buffer() may be filled.
  [[nodiscard]] bool idle() const { return state_.load(std::memory_order_acquire) == kIdle; }
  [[nodiscard]] std::span<std::uint8_t> buffer() { return payload_; }
  /// Hands the first `length` bytes of buffer() to the writer; false (nothing asked) unless
  /// idle() and 0 < length <= buffer().size().
  [[nodiscard]] bool request(std::uint16_t schema_version, std::size_t length);
  /// The writer's side: writes a requested payload into `store`; true when it wrote (or tried).
  bool service(ParamStore& store, std::span<std::uint8_t> scratch);
  /// The task's side: the finished write's result (then idle again), or nullopt while none.
  [[nodiscard]] std::optional<Result<std::uint32_t, hal::Error>> take_result();

 private:
  enum : std::uint8_t { kIdle, kRequested, kWriting, kDone };
  std::span<std::uint8_t> payload_;
  std::atomic<std::uint8_t> state_{kIdle};
  std::uint16_t schema_version_ = 0;
  std::size_t length_ = 0;
  Result<std::uint32_t, hal::Error> result_{0U};
};

}  // namespace gimbal::fw
