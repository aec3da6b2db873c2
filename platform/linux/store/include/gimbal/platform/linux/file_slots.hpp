// FileSlots: a store's two slots (hal::NvSlots) as files in a folder, <dir>/<name>0.bin and
// <dir>/<name>1.bin (name "slot": the parameter store; "bias": the warm start's bias store),
// each replaced atomically: the new bytes go to <name>N.tmp, which is fsynced, renamed over
// <name>N.bin, and then the folder is fsynced, so a power cut leaves the old file or the new one
// (a left-over .tmp is never read, and the next write truncates it). A missing slot file is an
// empty slot.
//
// cut_after(n), for the power-cut tests: the next write stops after n bytes of its temporary
// file, as a power cut there would (no rename), and returns kIo.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "gimbal/hal/nv_slots.hpp"

namespace gimbal::platform::linux_os {

class FileSlots final : public hal::NvSlots {
 public:
  static constexpr std::size_t kCapacity = 64 * 1024;

  /// capacity: a slot's bytes at most (a firmware's store buffer: Firmware::kStoreSlotBytes).
  explicit FileSlots(std::string dir, std::size_t capacity = kCapacity, std::string name = "slot")
      : dir_(std::move(dir)), name_(std::move(name)), capacity_(capacity) {}

  [[nodiscard]] std::string slot_path(std::size_t slot) const;
  void cut_after(std::uint64_t bytes) { cut_ = bytes; }
  /// errno of the last failed call (0: none), for the caller's message.
  [[nodiscard]] int last_errno() const { return errno_; }

 private:
  [[nodiscard]] std::size_t DoCapacity() const override { return capacity_; }
  gimbal::Result<std::size_t, hal::Error> DoRead(std::size_t slot,
                                                 std::span<std::uint8_t> out) override;
  hal::Status DoWrite(std::size_t slot, std::span<const std::uint8_t> data) override;
  hal::Status fail();

  std::string dir_;
  std::string name_;
  std::size_t capacity_ = kCapacity;
  std::uint64_t cut_ = std::numeric_limits<std::uint64_t>::max();
  int errno_ = 0;
};

}  // namespace gimbal::platform::linux_os
