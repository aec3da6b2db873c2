// CRC-8 (poly 0x1D) against published check values and the E2E profile-11 frame layout.
#include "gimbal/drivers/can/crc8.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>

namespace gimbal::drivers::can {
namespace {

std::uint8_t j1850(std::initializer_list<std::uint8_t> bytes) {
  const std::vector<std::uint8_t> v(bytes);
  return crc8(v.data(), v.size(), 0xFF, 0xFF);
}

TEST(Crc8, SaeJ1850CheckValueOf123456789Is4B) {
  const char* s = "123456789";
  EXPECT_EQ(crc8(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s), 0xFF, 0xFF), 0x4B);
}

TEST(Crc8, ZeroInitZeroXorCheckValueIs37) {
  // The profile-11 parameters (start 0x00, final XOR 0x00): catalogued as CRC-8/GSM-A.
  const char* s = "123456789";
  EXPECT_EQ(
      crc8(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s), kE2eCrcInit, kE2eCrcXorOut),
      0x37);
}

TEST(Crc8, AutosarCrcLibrarySaeJ1850Examples) {
  // AUTOSAR SWS CRC Library, Crc_CalculateCRC8 (SAE J1850) check values.
  EXPECT_EQ(j1850({0x00, 0x00, 0x00, 0x00}), 0x59);
  EXPECT_EQ(j1850({0xF2, 0x01, 0x83}), 0x37);
  EXPECT_EQ(j1850({0x0F, 0xAA, 0x00, 0x55}), 0x79);
  EXPECT_EQ(j1850({0x00, 0xFF, 0x55, 0x11}), 0xB8);
  EXPECT_EQ(j1850({0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}), 0xCB);
  EXPECT_EQ(j1850({0x92, 0x6B, 0x55}), 0x8C);
  EXPECT_EQ(j1850({0xFF, 0xFF, 0xFF, 0xFF}), 0x74);
}

TEST(E2eP11, CrcCoversDataIdLowHighThenBytesOneToSeven) {
  Payload p{0x00, 0x03, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66};
  const std::uint16_t data_id = 0x0123;
  const std::array<std::uint8_t, 9> in{0x23, 0x01, 0x03, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66};
  EXPECT_EQ(e2e_p11_crc(data_id, p), crc8(in.data(), in.size(), 0x00, 0x00));
  // Byte 0 (the CRC itself) is not covered.
  Payload q = p;
  q[0] = 0xAB;
  EXPECT_EQ(e2e_p11_crc(data_id, q), e2e_p11_crc(data_id, p));
}

TEST(E2eP11, ProtectWritesCounterNibbleAndKeepsTheHighNibble) {
  Payload p{0x00, 0xA0, 1, 2, 3, 4, 5, 6};
  e2e_p11_protect(0x100, 7, p);
  EXPECT_EQ(p[1], 0xA7);
  EXPECT_EQ(e2e_p11_counter(p), 7);
  EXPECT_EQ(p[0], e2e_p11_crc(0x100, p));
}

TEST(E2eP11, AnotherDataIdOrAnyFlippedBitFailsTheCheck) {
  Payload p{0x00, 0x05, 0x10, 0x20, 0x30, 0x40, 0x50, 0x60};
  e2e_p11_protect(0x101, 5, p);
  EXPECT_NE(e2e_p11_crc(0x100, p), p[0]);  // masquerade: same bytes under another ID
  for (std::size_t byte = 0; byte < p.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Payload q = p;
      q[byte] = static_cast<std::uint8_t>(q[byte] ^ (1U << bit));
      EXPECT_NE(e2e_p11_crc(0x101, q), q[0]) << "byte " << byte << " bit " << bit;
    }
  }
}

}  // namespace
}  // namespace gimbal::drivers::can
