#include "gimbal/firmware/recording/recording_can_bus.hpp"

namespace gimbal::fw {

hal::Status RecordingCanBus::DoSend(const hal::CanFrame& frame) {
  hal::Status sent = inner_.send(frame);
  if (sent) {
    (void)queue_.push(
        {.frame = frame, .time_ns = clock_.now_ns(), .direction = FrameDirection::kTx});
  }
  return sent;
}

gimbal::Result<hal::CanFrame, hal::Error> RecordingCanBus::DoReceive() {
  gimbal::Result<hal::CanFrame, hal::Error> got = inner_.receive();
  if (got) {
    (void)queue_.push(
        {.frame = *got, .time_ns = got->rx_time_ns, .direction = FrameDirection::kRx});
  }
  return got;
}

}  // namespace gimbal::fw
