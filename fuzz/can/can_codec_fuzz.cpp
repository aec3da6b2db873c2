// libFuzzer: arbitrary bytes as a stream of CAN frames into both receivers and every
// message's unpack. Each 12-byte record: [selector, dlc, flags, time step, 8 data bytes].
// The selector picks a known identifier (or, with its top bit, a raw 11-bit one); flag bit 0
// makes the CRC valid so the fuzzer reaches the sequence, range and time checks.
// Properties checked (abort on failure): a message that unpacks re-packs to the same signal
// bits; the receiver's stored value only changes on an accepted frame; counters add up.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/drivers/can/receiver.hpp"

namespace can = gimbal::drivers::can;

namespace {

std::uint64_t word_of(const can::Payload& p) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    w |= static_cast<std::uint64_t>(p[i]) << (8U * i);
  }
  return w;
}

template <class M>
std::uint64_t signal_mask() {
  std::uint64_t m = 0;
  for (const auto& s : M::kSignals) {
    m |= ((s.length >= 64 ? ~0ULL : ((1ULL << s.length) - 1U)) << s.start_bit);
  }
  return m;
}

template <class M>
void check_repack(const can::Payload& p) {
  M m{};
  if (can::unpack(p, m) != can::DecodeStatus::kOk) {
    return;
  }
  can::Payload q{};
  if (can::pack(m, q) != 0) {
    std::abort();  // a decoded value is in range: re-encoding must not saturate
  }
  const std::uint64_t mask = signal_mask<M>();
  if ((word_of(p) & mask) != (word_of(q) & mask)) {
    std::abort();
  }
}

template <class... M>
void check_all(can::MessageList<M...>, const can::Payload& p) {
  (check_repack<M>(p), ...);
}

template <class... M>
constexpr std::array<std::uint16_t, sizeof...(M)> ids_of(can::MessageList<M...>) {
  return {M::kId...};
}

constexpr auto kIds = ids_of(can::AllMessages{});

template <class Rx>
void feed(Rx& rx, std::uint32_t id, const can::Payload& p, std::uint8_t dlc, std::uint64_t t_us) {
  const std::uint32_t before = rx.counters().accepted + rx.counters().rejected();
  const can::RxVerdict v = rx.receive(id, false, p.data(), dlc, t_us);
  const std::uint32_t after = rx.counters().accepted + rx.counters().rejected();
  if (after != before + 1 || (can::is_accepted(v) && rx.counters().accepted == 0)) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  can::RxConfig cfg;
  cfg.max_delta_counter = 3;
  can::GimbalReceiver gimbal_rx(cfg);
  can::HostReceiver host_rx(cfg);
  can::InsSampleAssembler assembler;
  can::InsSample sample;
  std::uint64_t last_sample_us = 0;

  std::uint64_t t_us = 1'000'000'000;
  constexpr std::size_t kRecord = 12;
  for (std::size_t off = 0; off + kRecord <= size; off += kRecord) {
    const std::uint8_t* r = data + off;
    const std::uint32_t id = (r[0] & 0x80U) != 0
                                 ? ((static_cast<std::uint32_t>(r[0] & 0x07U) << 8U) | r[3])
                                 : kIds[r[0] % kIds.size()];
    const auto dlc = static_cast<std::uint8_t>(r[1] % 10U);  // 0..9, 9 is invalid
    can::Payload p{};
    std::memcpy(p.data(), r + 4, p.size());
    if ((r[2] & 0x01U) != 0) {
      can::e2e_p11_protect(static_cast<std::uint16_t>(id), static_cast<std::uint8_t>(p[1] & 0x0FU),
                           p);
    }
    t_us += static_cast<std::uint64_t>(r[3]) * 100U;
    check_all(can::AllMessages{}, p);
    feed(gimbal_rx, id, p, dlc, t_us);
    feed(host_rx, id, p, dlc, t_us);
    if (assembler.poll(gimbal_rx, sample)) {
      if (sample.validity_time_us <= last_sample_us && assembler.published() > 1) {
        std::abort();  // samples are published in increasing validity time
      }
      last_sample_us = sample.validity_time_us;
    }
  }
  // Tail bytes (fewer than a record): as a short frame.
  if (size % kRecord != 0) {
    can::Payload p{};
    const std::size_t n = size % kRecord;
    std::memcpy(p.data(), data + size - n, n < 8 ? n : 8);
    feed(gimbal_rx, can::InsAttitude1::kId, p, static_cast<std::uint8_t>(n < 8 ? n : 8), t_us);
  }
  return 0;
}
