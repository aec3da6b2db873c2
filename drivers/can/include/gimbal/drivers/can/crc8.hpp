// CRC-8 with the SAE J1850 polynomial 0x1D (MSB first, no reflection), and the AUTOSAR E2E
// profile 11 protection of one frame (docs/protocols/can.md, "E2E").
//
// E2E profile 11 as used here (DataIDMode BOTH, CRC at byte 0, counter at bits 8..11):
//   CRC = crc8(init 0x00, xorout 0x00) over
//         [DataID low byte, DataID high byte, payload byte 1, ..., payload byte 7]
// That is CRC-8/SAE-J1850's polynomial with AUTOSAR's profile-11 start and final XOR values
// (both 0x00; the plain CRC-8/SAE-J1850 uses 0xFF and 0xFF). The counter runs 0..14 and
// wraps to 0; 15 is invalid. Data ID = the 11-bit CAN identifier.
#pragma once

#include <cstddef>
#include <cstdint>

#include "gimbal/drivers/can/signal.hpp"

namespace gimbal::drivers::can {

inline constexpr std::uint8_t kCrc8Poly = 0x1D;
inline constexpr std::uint8_t kE2eCrcInit = 0x00;
inline constexpr std::uint8_t kE2eCrcXorOut = 0x00;
inline constexpr std::uint8_t kCounterModulo = 15;  ///< counter values 0..14

/// Continues a CRC-8 (poly 0x1D) from register value `crc` over `n` bytes (no final XOR).
[[nodiscard]] std::uint8_t crc8_update(std::uint8_t crc, const std::uint8_t* data, std::size_t n);
/// Full CRC-8/poly 0x1D with the given init and final XOR (SAE J1850: 0xFF, 0xFF).
[[nodiscard]] std::uint8_t crc8(const std::uint8_t* data, std::size_t n, std::uint8_t init,
                                std::uint8_t xor_out);

/// The profile-11 CRC of a payload (byte 0 is ignored).
[[nodiscard]] std::uint8_t e2e_p11_crc(std::uint16_t data_id, const Payload& p);
/// Writes the counter (bits 8..11) and then the CRC (byte 0).
void e2e_p11_protect(std::uint16_t data_id, std::uint8_t counter, Payload& p);
[[nodiscard]] inline std::uint8_t e2e_p11_counter(const Payload& p) {
  return static_cast<std::uint8_t>(p[1] & 0x0FU);
}

}  // namespace gimbal::drivers::can
