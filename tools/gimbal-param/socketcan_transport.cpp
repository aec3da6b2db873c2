#include "socketcan_transport.hpp"

#include <array>
#include <chrono>
#include <thread>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"

namespace gimbal::tools::param {

namespace can = drivers::can;
namespace lx = platform::linux_os;

SocketCanTransport::SocketCanTransport(const std::string& interface, std::uint64_t timeout_ns)
    : bus_(lx::SocketCanConfig{.interface = interface}), timeout_ns_(timeout_ns) {}

std::optional<std::string> SocketCanTransport::open() {
  if (!bus_.open()) {
    return bus_.error_message();
  }
  const std::array<hal::CanFilter, 1> only_responses = {
      hal::CanFilter{can::ParamRsp::kId, 0x7FF, false}};
  if (!bus_.set_filters(only_responses)) {
    return "cannot set the receive filter: " + bus_.error_message();
  }
  return std::nullopt;
}

std::optional<std::uint8_t> SocketCanTransport::send(const can::ParamReq& r) {
  const can::RawFrame f = tx_.encode_next(r);
  if (!bus_.send(can::to_hal(f)).has_value()) {
    return std::nullopt;
  }
  return can::e2e_p11_counter(f.data);
}

std::optional<can::ParamRsp> SocketCanTransport::receive() {
  const std::uint64_t until = lx::monotonic_ns() + timeout_ns_;
  while (true) {
    if (lx::monotonic_ns() >= until) {
      return std::nullopt;  // also under a stream of frames that fail the checks
    }
    auto frame = bus_.receive();
    if (frame.has_value()) {
      const can::RxVerdict v = rx_.receive(frame->id, frame->extended, frame->data.data(),
                                           frame->dlc, frame->rx_time_ns / 1000U);
      if (frame->id == can::ParamRsp::kId && can::is_accepted(v)) {
        return rx_.latest<can::ParamRsp>().value;
      }
      continue;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace gimbal::tools::param
