// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF), the
// check of the parameter store's records. crc32("123456789") = 0xCBF43926. Portable, no table.
#pragma once

#include <cstdint>
#include <span>

namespace gimbal::fw {

/// Continues crc (from a previous call, or 0 for a fresh start) over data.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace gimbal::fw
