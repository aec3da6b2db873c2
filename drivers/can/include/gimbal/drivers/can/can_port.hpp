// The hal side of the codec: frames between hal::CanBus and the pure receiver/transmitter.
// Kept apart from the codec headers so the codec builds without <expected> (clang 14 fuzz).
//
// - to_hal(): a protected RawFrame as a hal::CanFrame (standard identifier, DLC 8).
// - drain(): reads up to max_frames from the bus (never blocks: stops at kWouldBlock) and
//   feeds each to the receiver with its receive time in us; returns the frames read.
#pragma once

#include <cstddef>
#include <cstdint>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/hal/can_bus.hpp"

namespace gimbal::drivers::can {

[[nodiscard]] inline hal::CanFrame to_hal(const RawFrame& f) {
  hal::CanFrame out;
  out.id = f.id;
  out.extended = false;
  out.dlc = f.dlc;
  out.data = f.data;
  return out;
}

/// on_frame(frame, verdict) after each frame, for a message that is not only "the latest value"
/// (the parameter requests, which are queued).
template <class Rx, class OnFrame>
std::size_t drain(hal::CanBus& bus, Rx& rx, std::size_t max_frames, OnFrame&& on_frame) {
  std::size_t n = 0;
  while (n < max_frames) {
    auto frame = bus.receive();
    if (!frame.has_value()) {
      break;
    }
    ++n;
    const RxVerdict v = rx.receive(frame->id, frame->extended, frame->data.data(), frame->dlc,
                                   frame->rx_time_ns / est::units::kNsPerUs);
    on_frame(*frame, v);
  }
  return n;
}

template <class Rx>
std::size_t drain(hal::CanBus& bus, Rx& rx, std::size_t max_frames) {
  return drain(bus, rx, max_frames, [](const hal::CanFrame&, RxVerdict) {});
}

}  // namespace gimbal::drivers::can
