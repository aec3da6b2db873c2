// Non-volatile storage in two slots (A and B), for the persistent parameter store
// (firmware/store, docs/firmware/store.md).
//
// Contract:
// - capacity() is the most bytes a slot holds; the same for both slots.
// - read(slot, out) copies the slot's bytes into out and returns how many it held: 0 for a slot
//   never written (or erased), at most out.size() (a longer slot is kOverflow). A slot above 1
//   is kInvalidArgument; a failing medium kIo.
// - write(slot, data) replaces the slot's bytes with data (1..capacity(), else
//   kInvalidArgument). A power cut may stop it anywhere: on a file system the platform makes
//   it atomic (the old bytes or the new ones), on flash the slot is erased and programmed in
//   order, so a cut leaves a partial slot. The other slot is never touched. The store's CRCs
//   tell a partial slot from a whole one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "gimbal/hal/result.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

class NvSlots {
 public:
  static constexpr std::size_t kSlots = 2;

  virtual ~NvSlots() = default;

  [[nodiscard]] std::size_t capacity() const { return DoCapacity(); }

  [[nodiscard]] Result<std::size_t, Error> read(std::size_t slot, std::span<std::uint8_t> out) {
    if (slot >= kSlots) {
      return std::unexpected(Error::kInvalidArgument);
    }
    return DoRead(slot, out);
  }

  [[nodiscard]] Status write(std::size_t slot, std::span<const std::uint8_t> data) {
    if (slot >= kSlots || data.empty() || data.size() > capacity()) {
      return std::unexpected(Error::kInvalidArgument);
    }
    return DoWrite(slot, data);
  }

 private:
  [[nodiscard]] virtual std::size_t DoCapacity() const = 0;
  virtual Result<std::size_t, Error> DoRead(std::size_t slot, std::span<std::uint8_t> out) = 0;
  virtual Status DoWrite(std::size_t slot, std::span<const std::uint8_t> data) = 0;
};

}  // namespace gimbal::hal
