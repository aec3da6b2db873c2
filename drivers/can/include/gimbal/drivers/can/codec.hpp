// Pack and unpack of the message structs (gimbal/drivers/can/messages.hpp) and whole-frame
// encode with E2E profile-11 protection. Pure functions: no state, no heap, no clock, no hal.
//
// - pack(): writes every signal; saturates out-of-range values to the signal's range and
//   wraps full-circle angles (returns how many signals saturated; the sender counts them).
// - unpack(): kOutOfRange when any signal's physical value lies outside its DBC range; `out`
//   is then left untouched (decoding never replaces good data with bad).
// - encode(): pack + counter + CRC, DLC 8, standard 11-bit identifier.
// - check_e2e(): CRC only; sequence checks live in the receiver (receiver.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/drivers/can/signal.hpp"

namespace gimbal::drivers::can {

inline constexpr std::uint8_t kFrameDlc = 8;

struct RawFrame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  Payload data{};
};

enum class DecodeStatus : std::uint8_t { kOk, kOutOfRange };

/// Calls f(spec, field&) for each signal of m, in kSignals order.
template <class M, class F>
void for_each_signal(M& m, F&& f) {
  auto refs = m.fields();
  static_assert(std::tuple_size_v<decltype(refs)> == M::kSignals.size(),
                "fields() and kSignals disagree");
  [&]<std::size_t... I>(std::index_sequence<I...>) { (f(M::kSignals[I], std::get<I>(refs)), ...); }
  (std::make_index_sequence<M::kSignals.size()>{});
}

template <class M>
[[nodiscard]] std::uint8_t pack(const M& m, Payload& p) {
  M copy = m;
  std::uint8_t saturated = 0;
  for_each_signal(copy, [&](const SignalSpec& s, auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    bool sat = false;
    std::uint64_t raw = 0;
    if constexpr (std::is_same_v<T, bool>) {
      raw = field ? 1U : 0U;
    } else if constexpr (std::is_same_v<T, double>) {
      raw = si_to_raw(s, field, sat);
    } else {
      raw = int_to_raw(s, static_cast<std::uint64_t>(field), sat);
    }
    saturated = static_cast<std::uint8_t>(saturated + (sat ? 1U : 0U));
    write_bits(p, s.start_bit, s.length, raw);
  });
  return saturated;
}

template <class M>
[[nodiscard]] DecodeStatus unpack(const Payload& p, M& out) {
  M tmp{};
  bool all_in_range = true;
  for_each_signal(tmp, [&](const SignalSpec& s, auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    const std::uint64_t raw = read_bits(p, s.start_bit, s.length);
    if constexpr (std::is_same_v<T, bool>) {
      field = raw != 0;
    } else if constexpr (std::is_same_v<T, double>) {
      bool ok = true;
      field = raw_to_si(s, raw, ok);
      all_in_range = all_in_range && ok;
    } else {
      field = static_cast<T>(raw);
      all_in_range =
          all_in_range && static_cast<double>(raw) <= s.max && static_cast<double>(raw) >= s.min;
    }
  });
  if (!all_in_range) {
    return DecodeStatus::kOutOfRange;
  }
  out = tmp;
  return DecodeStatus::kOk;
}

/// One protected frame of m with the given counter (0..14). `saturated`, when given, receives
/// the number of signals that were clamped.
template <class M>
[[nodiscard]] RawFrame encode(const M& m, std::uint8_t counter, std::uint8_t* saturated = nullptr) {
  RawFrame f;
  f.id = M::kId;
  f.dlc = kFrameDlc;
  const std::uint8_t sat = pack(m, f.data);
  if (saturated != nullptr) {
    *saturated = sat;
  }
  e2e_p11_protect(M::kId, static_cast<std::uint8_t>(counter % kCounterModulo), f.data);
  return f;
}

[[nodiscard]] inline bool check_e2e_crc(std::uint16_t data_id, const Payload& p) {
  return e2e_p11_crc(data_id, p) == p[0];
}

/// Keeps one rolling counter per message of a list (the sending side).
template <class List>
class Transmitter;

template <class... M>
class Transmitter<MessageList<M...>> {
 public:
  /// Encodes m with its message's next counter value; saturated signals are added to
  /// saturated_signals().
  template <class Msg>
  [[nodiscard]] RawFrame encode_next(const Msg& m) {
    std::uint8_t& c = counters_[index_of<Msg>()];
    std::uint8_t sat = 0;
    RawFrame f = encode(m, c, &sat);
    c = static_cast<std::uint8_t>((c + 1U) % kCounterModulo);
    saturated_ += sat;
    return f;
  }
  [[nodiscard]] std::uint32_t saturated_signals() const { return saturated_; }

 private:
  template <class Msg>
  static constexpr std::size_t index_of() {
    constexpr bool match[] = {std::is_same_v<Msg, M>...};
    for (std::size_t i = 0; i < sizeof...(M); ++i) {
      if (match[i]) {
        return i;
      }
    }
    static_assert((std::is_same_v<Msg, M> || ...), "message not in this list");
    return 0;
  }
  std::uint8_t counters_[sizeof...(M)]{};
  std::uint32_t saturated_ = 0;
};

using GimbalTransmitter = Transmitter<HostRxMessages>;  ///< what the gimbal sends
using HostTransmitter = Transmitter<GimbalRxMessages>;  ///< what the INS and host send

}  // namespace gimbal::drivers::can
