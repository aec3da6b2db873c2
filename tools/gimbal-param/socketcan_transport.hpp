#pragma once
// ParamTransport over SocketCAN (gimbal-param): the requests with their E2E counter, the
// responses through the host receiver's checks, a receive filter on GMB_ParamRsp only, and a
// timeout per response (polled every 200 us: the bus is non-blocking).
#include <cstdint>
#include <optional>
#include <string>

#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "param_client.hpp"

namespace gimbal::tools::param {

class SocketCanTransport final : public ParamTransport {
 public:
  SocketCanTransport(const std::string& interface, std::uint64_t timeout_ns);
  /// Opens the socket and sets the filter; the error names the interface.
  [[nodiscard]] std::optional<std::string> open();
  [[nodiscard]] std::optional<std::uint8_t> send(const drivers::can::ParamReq& r) override;
  [[nodiscard]] std::optional<drivers::can::ParamRsp> receive() override;

 private:
  platform::linux_os::SocketCanBus bus_;
  std::uint64_t timeout_ns_;
  drivers::can::HostTransmitter tx_;
  drivers::can::HostReceiver rx_;
};

}  // namespace gimbal::tools::param
