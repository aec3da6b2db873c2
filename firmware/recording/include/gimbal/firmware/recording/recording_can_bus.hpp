// RecordingCanBus: a hal::CanBus that forwards everything to another bus and copies each frame
// it sends (stamped with the injected clock) and each frame it receives (with its receive time)
// into a RecordQueue. It adds one bounded, non-blocking push per frame to the caller's path:
// the inner loop is not disturbed, and a full queue costs a counted drop, never a wait.
// Frames the inner bus refuses to send are not recorded (they were not on the bus).
#pragma once

#include <cstdint>
#include <expected>
#include <span>

#include "gimbal/firmware/recording/frame_queue.hpp"
#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw {

class RecordingCanBus final : public hal::CanBus {
 public:
  RecordingCanBus(hal::CanBus& inner, hal::MonotonicClock& clock, RecordQueue& queue)
      : inner_(inner), clock_(clock), queue_(queue) {}

 private:
  hal::Status DoSend(const hal::CanFrame& frame) override;
  gimbal::Result<hal::CanFrame, hal::Error> DoReceive() override;
  hal::Status DoSetFilters(std::span<const hal::CanFilter> filters) override {
    return inner_.set_filters(filters);
  }
  [[nodiscard]] hal::BusState DoState() const override { return inner_.state(); }
  [[nodiscard]] hal::CanCounters DoCounters() const override { return inner_.counters(); }
  hal::Status DoRecover() override { return inner_.recover(); }

  hal::CanBus& inner_;
  hal::MonotonicClock& clock_;
  RecordQueue& queue_;
};

}  // namespace gimbal::fw
