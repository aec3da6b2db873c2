#include "gimbal/platform/sim/flash_slots.hpp"

#include <algorithm>

namespace gimbal::sim {

void FlashSlots::erase_all() {
  for (auto& s : sectors_) {
    s.fill(0xFF);
  }
}

bool FlashSlots::change(std::size_t slot, std::size_t at, std::uint8_t value, bool erase) {
  if (budget_ == 0) {
    return false;
  }
  --budget_;
  ++changed_;
  std::uint8_t& cell = sectors_[slot][at];
  cell = erase ? std::uint8_t{0xFF} : static_cast<std::uint8_t>(cell & value);
  return true;
}

gimbal::Result<std::size_t, hal::Error> FlashSlots::DoRead(std::size_t slot,
                                                           std::span<std::uint8_t> out) {
  const auto& s = sectors_[slot];
  const std::uint32_t n = static_cast<std::uint32_t>(s[kDataBytes]) |
                          (static_cast<std::uint32_t>(s[kDataBytes + 1]) << 8U) |
                          (static_cast<std::uint32_t>(s[kDataBytes + 2]) << 16U) |
                          (static_cast<std::uint32_t>(s[kDataBytes + 3]) << 24U);
  // Erased (0xFFFFFFFF) or a length word a cut left half programmed: the data area as it is,
  // which the store's CRCs judge.
  const std::size_t bytes = n <= kDataBytes ? n : kDataBytes;
  if (bytes > out.size()) {
    return std::unexpected(hal::Error::kOverflow);
  }
  std::copy_n(s.begin(), bytes, out.begin());
  return bytes;
}

hal::Status FlashSlots::DoWrite(std::size_t slot, std::span<const std::uint8_t> data) {
  for (std::size_t i = 0; i < kSectorBytes; ++i) {
    if (!change(slot, i, 0xFF, true)) {
      return std::unexpected(hal::Error::kIo);
    }
  }
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (!change(slot, i, data[i], false)) {
      return std::unexpected(hal::Error::kIo);
    }
  }
  const auto n = static_cast<std::uint32_t>(data.size());
  for (std::size_t i = 0; i < 4; ++i) {
    if (!change(slot, kDataBytes + i, static_cast<std::uint8_t>(n >> (8U * i)), false)) {
      return std::unexpected(hal::Error::kIo);
    }
  }
  return {};
}

}  // namespace gimbal::sim
