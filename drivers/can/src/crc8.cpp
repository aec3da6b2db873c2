#include "gimbal/drivers/can/crc8.hpp"

#include <array>

namespace gimbal::drivers::can {
namespace {

constexpr std::array<std::uint8_t, 256> make_table() {
  std::array<std::uint8_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i;
    for (int b = 0; b < 8; ++b) {
      c = (c & 0x80U) != 0 ? ((c << 1U) ^ kCrc8Poly) : (c << 1U);
    }
    t[i] = static_cast<std::uint8_t>(c & 0xFFU);
  }
  return t;
}

constexpr std::array<std::uint8_t, 256> kTable = make_table();

}  // namespace

std::uint8_t crc8_update(std::uint8_t crc, const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    crc = kTable[static_cast<std::uint8_t>(crc ^ data[i])];
  }
  return crc;
}

std::uint8_t crc8(const std::uint8_t* data, std::size_t n, std::uint8_t init,
                  std::uint8_t xor_out) {
  return static_cast<std::uint8_t>(crc8_update(init, data, n) ^ xor_out);
}

std::uint8_t e2e_p11_crc(std::uint16_t data_id, const Payload& p) {
  const std::array<std::uint8_t, 2> id{static_cast<std::uint8_t>(data_id & 0xFFU),
                                       static_cast<std::uint8_t>(data_id >> 8U)};
  std::uint8_t crc = crc8_update(kE2eCrcInit, id.data(), id.size());
  crc = crc8_update(crc, p.data() + 1, p.size() - 1);
  return static_cast<std::uint8_t>(crc ^ kE2eCrcXorOut);
}

void e2e_p11_protect(std::uint16_t data_id, std::uint8_t counter, Payload& p) {
  p[1] = static_cast<std::uint8_t>((p[1] & 0xF0U) | (counter & 0x0FU));
  p[0] = e2e_p11_crc(data_id, p);
}

}  // namespace gimbal::drivers::can
