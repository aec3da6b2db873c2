// Little-endian fields in a byte buffer: what the stores' records (firmware/store's slot
// header, the parameter blob, the bias record) are written in, whatever the CPU's order.
// The caller keeps at + bytes inside the span. Portable, header-only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace gimbal::hal {

/// The low `bytes` bytes of v (1..8) at out[at], lowest first.
inline void put_le(std::span<std::uint8_t> out, std::size_t at, std::uint64_t v,
                   std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) {
    out[at + i] = static_cast<std::uint8_t>(v >> (8U * i));
  }
}

/// `bytes` bytes (1..8) at in[at], lowest first.
[[nodiscard]] inline std::uint64_t get_le(std::span<const std::uint8_t> in, std::size_t at,
                                          std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) {
    v |= static_cast<std::uint64_t>(in[at + i]) << (8U * i);
  }
  return v;
}

}  // namespace gimbal::hal
