#include "gimbal/drivers/can/receiver.hpp"

namespace gimbal::drivers::can {

// Compiled here once with the board flags (-fno-exceptions -fno-rtti).
template class Receiver<GimbalRxMessages>;
template class Receiver<HostRxMessages>;
template class Transmitter<GimbalRxMessages>;
template class Transmitter<HostRxMessages>;

const char* to_string(RxVerdict v) {
  switch (v) {
    case RxVerdict::kAccepted:
      return "accepted";
    case RxVerdict::kAcceptedAfterGap:
      return "accepted after a counter gap";
    case RxVerdict::kUnknownId:
      return "unknown identifier";
    case RxVerdict::kWrongLength:
      return "wrong length";
    case RxVerdict::kBadCrc:
      return "bad CRC";
    case RxVerdict::kInvalidCounter:
      return "invalid counter";
    case RxVerdict::kRepeatedCounter:
      return "repeated counter";
    case RxVerdict::kCounterJump:
      return "counter jump";
    case RxVerdict::kOutOfRange:
      return "value out of range";
    case RxVerdict::kStale:
      return "stale timestamp";
    case RxVerdict::kFuture:
      return "timestamp in the future";
  }
  return "unknown";
}

void RxCounters::count(RxVerdict v) {
  switch (v) {
    case RxVerdict::kAccepted:
      ++accepted;
      break;
    case RxVerdict::kAcceptedAfterGap:
      ++accepted;
      ++accepted_after_gap;
      break;
    case RxVerdict::kUnknownId:
      ++unknown_id;
      break;
    case RxVerdict::kWrongLength:
      ++wrong_length;
      break;
    case RxVerdict::kBadCrc:
      ++bad_crc;
      break;
    case RxVerdict::kInvalidCounter:
      ++invalid_counter;
      break;
    case RxVerdict::kRepeatedCounter:
      ++repeated_counter;
      break;
    case RxVerdict::kCounterJump:
      ++counter_jump;
      break;
    case RxVerdict::kOutOfRange:
      ++out_of_range;
      break;
    case RxVerdict::kStale:
      ++stale;
      break;
    case RxVerdict::kFuture:
      ++future;
      break;
  }
}

std::int32_t time_tag_age_us(std::uint64_t rx_time_us, std::uint32_t tag_us) {
  const std::uint32_t d =
      (static_cast<std::uint32_t>(rx_time_us & (kTimeTagModulo - 1U)) - tag_us) &
      (kTimeTagModulo - 1U);
  return d >= kTimeTagModulo / 2
             ? static_cast<std::int32_t>(d) - static_cast<std::int32_t>(kTimeTagModulo)
             : static_cast<std::int32_t>(d);
}

}  // namespace gimbal::drivers::can
