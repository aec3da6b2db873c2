// hal::CanBus over Linux SocketCAN (CAN_RAW, classic frames), for a real controller (can0) or
// a virtual one (vcan0).
//
// Usage: construct with the interface name, open() once at start-up (it names the interface in
// error_message() when it fails), then send()/receive() from the loop; neither ever blocks.
//
// Behaviour (docs/platform/linux.md has the details):
// - open(): a non-blocking CAN_RAW socket bound to the interface. A missing interface, a
//   kernel without CAN support or a non-CAN interface is kUnavailable, and error_message()
//   names the interface and the failing call. Every other call before a successful open() is
//   kUnavailable.
// - Receive times come from the kernel (SO_TIMESTAMPNS, CLOCK_REALTIME) and are converted to
//   the CLOCK_MONOTONIC epoch with the realtime-monotonic offset sampled at receive(); they
//   never lie in the future of CLOCK_MONOTONIC.
// - Error frames are subscribed (CAN_RAW_ERR_FILTER, every class) and decoded by receive()
//   into the counters and the bus state; they are never returned as data frames. Bus-off ends
//   when the kernel reports the restart (CAN_ERR_RESTARTED) or when data frames flow again;
//   error-passive ends on CAN_ERR_CRTL_ACTIVE or when the reported TEC and REC drop below 128.
// - A full transmit queue (ENOBUFS or EAGAIN) is kWouldBlock, counted in tx_dropped. Frames the
//   kernel dropped from the socket's receive queue (SO_RXQ_OVFL) and controller overflows
//   (CAN_ERR_CRTL_RX_OVERFLOW) are counted in rx_dropped.
// - recover(): Linux restarts a bus-off controller itself (`ip link set can0 type can
//   restart-ms 100`) or by hand (`ip link set can0 type can restart`), both needing
//   CAP_NET_ADMIN; recover() cannot restart it. It returns kBusOff while the state is bus-off
//   and success otherwise.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>
#include <string>

#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::platform::linux_os {

/// Bus state and controller counters as tracked from error frames (pure: no kernel needed).
struct CanErrorTracking {
  hal::BusState state = hal::BusState::kErrorActive;
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t controller_rx_overflows = 0;
  std::uint8_t tx_error_counter = 0;
  std::uint8_t rx_error_counter = 0;
};

/// Decodes one SocketCAN error frame (can_id with CAN_ERR_FLAG, data as in
/// <linux/can/error.h>) into `tracking`. Pure function, tested without a kernel.
void apply_error_frame(std::uint32_t can_id, std::span<const std::uint8_t, 8> data,
                       CanErrorTracking& tracking);

/// Notes that a data frame was received: a bus-off controller has restarted.
void note_data_frame(CanErrorTracking& tracking);

struct SocketCanConfig {
  std::string interface = "can0";
  /// SO_RCVBUF in bytes (0: the kernel's default). The kernel enforces a minimum.
  std::size_t rx_buffer_bytes = 0;
  /// SO_SNDBUF in bytes (0: the kernel's default).
  std::size_t tx_buffer_bytes = 0;
};

class SocketCanBus final : public hal::CanBus {
 public:
  explicit SocketCanBus(SocketCanConfig config);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  [[nodiscard]] hal::Status open();
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  /// Why the last open() or I/O call failed, naming the interface; empty after success.
  [[nodiscard]] const std::string& error_message() const { return error_message_; }

 private:
  hal::Status DoSend(const hal::CanFrame& frame) override;
  gimbal::Result<hal::CanFrame, hal::Error> DoReceive() override;
  hal::Status DoSetFilters(std::span<const hal::CanFilter> filters) override;
  [[nodiscard]] hal::BusState DoState() const override;
  [[nodiscard]] hal::CanCounters DoCounters() const override;
  hal::Status DoRecover() override;

  hal::Status fail(hal::Error error, const char* what, int err);

  SocketCanConfig config_;
  int fd_ = -1;
  std::string error_message_;
  CanErrorTracking errors_{};
  std::uint64_t tx_frames_ = 0;
  std::uint64_t rx_frames_ = 0;
  std::uint64_t tx_dropped_ = 0;
  std::uint64_t socket_rx_dropped_ = 0;  ///< sum of SO_RXQ_OVFL increments
  std::uint32_t last_rxq_ovfl_ = 0;      ///< the kernel's running SO_RXQ_OVFL count
};

}  // namespace gimbal::platform::linux_os
