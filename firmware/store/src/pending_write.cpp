#include "gimbal/firmware/store/pending_write.hpp"

namespace gimbal::fw {

bool PendingWrite::request(std::uint16_t schema_version, std::size_t length) {
  if (!idle() || length == 0 || length > payload_.size()) {
    return false;
  }
  schema_version_ = schema_version;
  length_ = length;
  state_.store(kRequested, std::memory_order_release);
  return true;
}

bool PendingWrite::service(ParamStore& store, std::span<std::uint8_t> scratch) {
  std::uint8_t expected = kRequested;
  if (!state_.compare_exchange_strong(expected, kWriting, std::memory_order_acquire)) {
    return false;
  }
  result_ = store.save(schema_version_, payload_.first(length_), scratch);
  state_.store(kDone, std::memory_order_release);
  return true;
}

std::optional<Result<std::uint32_t, hal::Error>> PendingWrite::take_result() {
  if (state_.load(std::memory_order_acquire) != kDone) {
    return std::nullopt;
  }
  const Result<std::uint32_t, hal::Error> r = result_;
  state_.store(kIdle, std::memory_order_release);
  return r;
}

}  // namespace gimbal::fw
