// The receiving side: checks every frame, counts each kind of rejection and keeps the last
// good value of each message (docs/protocols/can.md, "Receiver rules").
//
// Order of the checks (the first that fails decides the verdict):
//   1. identifier known to this receiver (standard 11-bit)         else kUnknownId
//   2. DLC == 8                                                    else kWrongLength
//   3. E2E profile-11 CRC (Data ID = CAN ID)                       else kBadCrc
//   4. counter value 0..14                                         else kInvalidCounter
//   5. counter step d = (counter - last) mod 15, per message:
//        first frame of a message: accepted (nothing to compare with);
//        d == 0: kRepeatedCounter (a duplicate; the reference is kept);
//        1 <= d <= max_delta_counter: accepted; d > 1 is a gap: kAcceptedAfterGap and
//          d - 1 added to frames_lost;
//        d > max_delta_counter: kCounterJump, rejected, but the reference moves to the new
//          counter, so the next in-sequence frame is accepted (resynchronisation costs one
//          frame, also after a long silence).
//      A frame that passed 3-5 advances the reference even if 6 or 7 reject it.
//   6. every signal inside its DBC range                           else kOutOfRange
//   7. messages with InsTimeTag: age = rx_time - validity time (unwrapped modulo 2^20 us to the
//      nearest, i.e. within +-524 ms); age > max_age_us: kStale; age < -max_future_us: kFuture.
// Only a frame that passes all checks replaces the stored value. No heap, no clock: the
// caller passes the receive time (the CAN receive timestamp, in the same time base as the
// INS validity time; see docs/protocols/can.md, "Time base").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"

namespace gimbal::drivers::can {

struct RxConfig {
  std::uint32_t max_age_us = 50'000;    ///< oldest validity time accepted, before rx time
  std::uint32_t max_future_us = 1'000;  ///< latest validity time accepted, after rx time
  std::uint8_t max_delta_counter = 3;   ///< largest counter step accepted (1..14)
};

enum class RxVerdict : std::uint8_t {
  kAccepted,
  kAcceptedAfterGap,
  kUnknownId,
  kWrongLength,
  kBadCrc,
  kInvalidCounter,
  kRepeatedCounter,
  kCounterJump,
  kOutOfRange,
  kStale,
  kFuture,
};

[[nodiscard]] constexpr bool is_accepted(RxVerdict v) {
  return v == RxVerdict::kAccepted || v == RxVerdict::kAcceptedAfterGap;
}

[[nodiscard]] const char* to_string(RxVerdict v);

struct RxCounters {
  std::uint32_t accepted = 0;            ///< includes accepted_after_gap
  std::uint32_t accepted_after_gap = 0;  ///< counter skipped 1..max_delta-1 frames
  std::uint32_t frames_lost = 0;         ///< sum of the skipped counter steps
  std::uint32_t unknown_id = 0;
  std::uint32_t wrong_length = 0;
  std::uint32_t bad_crc = 0;
  std::uint32_t invalid_counter = 0;
  std::uint32_t repeated_counter = 0;
  std::uint32_t counter_jump = 0;
  std::uint32_t out_of_range = 0;
  std::uint32_t stale = 0;
  std::uint32_t future = 0;

  [[nodiscard]] std::uint32_t rejected() const {
    return unknown_id + wrong_length + bad_crc + invalid_counter + repeated_counter + counter_jump +
           out_of_range + stale + future;
  }
  void count(RxVerdict v);
};

template <class M>
struct Latest {
  M value{};
  std::uint64_t rx_time_us = 0;
  std::uint64_t validity_time_us = 0;  ///< unwrapped InsTimeTag; rx_time_us when untagged
  std::uint32_t updates = 0;
  bool valid = false;  ///< at least one frame accepted
};

/// Signed age (rx - tag) of a 20-bit time tag, to the nearest wrap.
[[nodiscard]] std::int32_t time_tag_age_us(std::uint64_t rx_time_us, std::uint32_t tag_us);

template <class List>
class Receiver;

template <class... M>
class Receiver<MessageList<M...>> {
 public:
  static constexpr std::size_t kMessages = sizeof...(M);

  explicit Receiver(RxConfig config = {}) : config_(config) {}

  RxVerdict receive(std::uint32_t id, bool extended, const std::uint8_t* data, std::uint8_t dlc,
                    std::uint64_t rx_time_us) {
    RxVerdict v = RxVerdict::kUnknownId;
    if (!extended) {
      dispatch(id, data, dlc, rx_time_us, v, std::index_sequence_for<M...>{});
    }
    total_.count(v);
    return v;
  }
  RxVerdict receive(const RawFrame& f, std::uint64_t rx_time_us) {
    return receive(f.id, false, f.data.data(), f.dlc, rx_time_us);
  }

  template <class Msg>
  [[nodiscard]] const Latest<Msg>& latest() const {
    return std::get<Latest<Msg>>(latest_);
  }
  template <class Msg>
  [[nodiscard]] const RxCounters& counters_of() const {
    return per_message_[index_of<Msg>()];
  }
  /// All messages plus the unknown identifiers.
  [[nodiscard]] const RxCounters& counters() const { return total_; }
  [[nodiscard]] const RxConfig& config() const { return config_; }
  /// Forgets the counter references (e.g. after a bus-off recovery); values are kept.
  void reset_sequence() { sequence_ = {}; }

 private:
  struct Sequence {
    std::uint8_t last = 0;
    bool have = false;
  };

  template <class Msg>
  static constexpr std::size_t index_of() {
    constexpr bool match[] = {std::is_same_v<Msg, M>...};
    for (std::size_t i = 0; i < kMessages; ++i) {
      if (match[i]) {
        return i;
      }
    }
    return kMessages;
  }

  template <std::size_t... I>
  void dispatch(std::uint32_t id, const std::uint8_t* data, std::uint8_t dlc,
                std::uint64_t rx_time_us, RxVerdict& v, std::index_sequence<I...>) {
    (void)((id == M::kId ? (v = handle<M, I>(data, dlc, rx_time_us), true) : false) || ...);
  }

  template <class Msg, std::size_t I>
  RxVerdict handle(const std::uint8_t* data, std::uint8_t dlc, std::uint64_t rx_time_us) {
    const RxVerdict v = check<Msg, I>(data, dlc, rx_time_us);
    per_message_[I].count(v);
    return v;
  }

  template <class Msg, std::size_t I>
  RxVerdict check(const std::uint8_t* data, std::uint8_t dlc, std::uint64_t rx_time_us) {
    if (dlc != kFrameDlc || data == nullptr) {
      return RxVerdict::kWrongLength;
    }
    Payload p{};
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i] = data[i];
    }
    if (!check_e2e_crc(Msg::kId, p)) {
      return RxVerdict::kBadCrc;
    }
    const std::uint8_t counter = e2e_p11_counter(p);
    if (counter >= kCounterModulo) {
      return RxVerdict::kInvalidCounter;
    }
    Sequence& seq = sequence_[I];
    RxVerdict ok = RxVerdict::kAccepted;
    std::uint32_t lost = 0;
    if (seq.have) {
      const auto delta =
          static_cast<std::uint8_t>((counter + kCounterModulo - seq.last) % kCounterModulo);
      if (delta == 0) {
        return RxVerdict::kRepeatedCounter;
      }
      if (delta > config_.max_delta_counter) {
        seq.last = counter;
        return RxVerdict::kCounterJump;
      }
      if (delta > 1) {
        ok = RxVerdict::kAcceptedAfterGap;
        lost = delta - 1U;
      }
    }
    seq.last = counter;
    seq.have = true;
    per_message_[I].frames_lost += lost;
    total_.frames_lost += lost;

    Msg decoded{};
    if (unpack(p, decoded) != DecodeStatus::kOk) {
      return RxVerdict::kOutOfRange;
    }
    std::uint64_t validity_us = rx_time_us;
    if constexpr (Msg::kHasTimeTag) {
      const std::int32_t age = time_tag_age_us(rx_time_us, decoded.time_tag_us);
      if (age > static_cast<std::int64_t>(config_.max_age_us) ||
          (age > 0 && static_cast<std::uint64_t>(age) > rx_time_us)) {
        return RxVerdict::kStale;
      }
      if (age < -static_cast<std::int64_t>(config_.max_future_us)) {
        return RxVerdict::kFuture;
      }
      validity_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(rx_time_us) - age);
    }
    Latest<Msg>& l = std::get<Latest<Msg>>(latest_);
    l.value = decoded;
    l.rx_time_us = rx_time_us;
    l.validity_time_us = validity_us;
    ++l.updates;
    l.valid = true;
    return ok;
  }

  RxConfig config_;
  std::tuple<Latest<M>...> latest_{};
  std::array<RxCounters, kMessages> per_message_{};
  std::array<Sequence, kMessages> sequence_{};
  RxCounters total_{};
};

using GimbalReceiver = Receiver<GimbalRxMessages>;
using HostReceiver = Receiver<HostRxMessages>;

}  // namespace gimbal::drivers::can
