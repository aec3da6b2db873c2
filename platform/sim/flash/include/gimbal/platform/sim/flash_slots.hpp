// FlashSlots: two sectors of emulated NOR flash as the parameter store's slots (hal::NvSlots),
// as an MCU keeps them. A sector erases to 0xFF; programming can only clear bits (the byte
// becomes old AND new), so a byte is only right after its sector's erase. A write erases the
// slot's sector byte by byte, then programs the data and a 4-byte length word after the
// sector's data area, in order. A slot's bytes are its length word's worth of the sector
// (0xFFFFFFFF, erased: none).
//
// A power cut: cut_after(n) lets the next writes change n more bytes (erase and program alike)
// and then stops, the rest of the sector left as it was; the write returns kIo, and every write
// after it too until cut_after() is called again (the board is off). What the sectors hold
// then is what a reboot reads. Portable, no heap: the sectors are a fixed array.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "gimbal/hal/nv_slots.hpp"

namespace gimbal::sim {

class FlashSlots final : public hal::NvSlots {
 public:
  static constexpr std::size_t kSectorBytes = 4096;
  static constexpr std::size_t kDataBytes = kSectorBytes - 4;  ///< a slot's capacity

  FlashSlots() { erase_all(); }

  /// The next writes may change this many bytes in all, then power is lost.
  void cut_after(std::uint64_t bytes) { budget_ = bytes; }
  /// No cut (the default).
  void no_cut() { budget_ = std::numeric_limits<std::uint64_t>::max(); }
  [[nodiscard]] bool powered() const { return budget_ > 0; }
  /// Bytes changed (erased or programmed) by the writes since construction.
  [[nodiscard]] std::uint64_t bytes_changed() const { return changed_; }
  /// Flips bits of one stored byte (a medium's own corruption), for the tests.
  void corrupt(std::size_t slot, std::size_t at, std::uint8_t xor_mask) {
    sectors_[slot][at] ^= xor_mask;
  }

 private:
  [[nodiscard]] std::size_t DoCapacity() const override { return kDataBytes; }
  gimbal::Result<std::size_t, hal::Error> DoRead(std::size_t slot,
                                                 std::span<std::uint8_t> out) override;
  hal::Status DoWrite(std::size_t slot, std::span<const std::uint8_t> data) override;
  void erase_all();
  /// One byte changed, if power lasts: false when it is out.
  [[nodiscard]] bool change(std::size_t slot, std::size_t at, std::uint8_t value, bool erase);

  std::array<std::array<std::uint8_t, kSectorBytes>, kSlots> sectors_{};
  std::uint64_t budget_ = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t changed_ = 0;
};

}  // namespace gimbal::sim
