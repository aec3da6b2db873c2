// A classic CAN bus (11- or 29-bit identifiers, up to 8 data bytes): non-blocking send and
// receive, acceptance filters, bus state and error counters.
//
// Contract:
// - send(frame) queues one frame and returns at once: kWouldBlock when the transmit queue is
//   full (counted in tx_dropped), kBusOff while bus-off, kInvalidArgument for a dlc above 8 or
//   an identifier too large for its format.
// - receive() returns the oldest received frame or kWouldBlock when there is none; it never
//   waits. rx_time_ns is the receive time on the platform's monotonic clock (SO_TIMESTAMP on
//   Linux, converted to the CLOCK_MONOTONIC epoch). Frames lost to a full receive queue are
//   counted in rx_dropped.
// - set_filters(filters): a frame is received when (id & mask) == (filter.id & mask) for any
//   filter of its format; an empty list receives everything. At most kMaxFilters.
// - state() and counters() report the controller's error state (error-active, -passive,
//   bus-off), its error counters and the platform's tallies; recover() asks a bus-off
//   controller to restart (the platform may also restart by itself).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>

#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

struct CanFrame {
  std::uint32_t id = 0;
  bool extended = false;
  std::uint8_t dlc = 0;
  std::array<std::uint8_t, 8> data{};
  std::uint64_t rx_time_ns = 0;  ///< receive time (receive() only)
};

struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

enum class BusState : std::uint8_t { kErrorActive, kErrorPassive, kBusOff };

struct CanCounters {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_dropped = 0;    ///< send() refused: queue full
  std::uint64_t rx_dropped = 0;    ///< frames lost to a full receive queue
  std::uint64_t error_frames = 0;  ///< error frames seen
  std::uint64_t bus_off_events = 0;
  std::uint8_t tx_error_counter = 0;  ///< TEC, as the controller reports it
  std::uint8_t rx_error_counter = 0;  ///< REC
};

class CanBus {
 public:
  static constexpr std::size_t kMaxFilters = 16;

  virtual ~CanBus() = default;

  [[nodiscard]] Status send(const CanFrame& frame) {
    if (frame.dlc > 8 || frame.id > (frame.extended ? 0x1FFF'FFFFU : 0x7FFU)) {
      return std::unexpected(Error::kInvalidArgument);
    }
    return DoSend(frame);
  }
  [[nodiscard]] gimbal::Result<CanFrame, Error> receive() { return DoReceive(); }
  [[nodiscard]] Status set_filters(std::span<const CanFilter> filters) {
    if (filters.size() > kMaxFilters) {
      return std::unexpected(Error::kInvalidArgument);
    }
    return DoSetFilters(filters);
  }
  [[nodiscard]] BusState state() const { return DoState(); }
  [[nodiscard]] CanCounters counters() const { return DoCounters(); }
  [[nodiscard]] Status recover() { return DoRecover(); }

 private:
  virtual Status DoSend(const CanFrame& frame) = 0;
  virtual gimbal::Result<CanFrame, Error> DoReceive() = 0;
  virtual Status DoSetFilters(std::span<const CanFilter> filters) = 0;
  [[nodiscard]] virtual BusState DoState() const = 0;
  [[nodiscard]] virtual CanCounters DoCounters() const = 0;
  virtual Status DoRecover() = 0;
};

}  // namespace gimbal::hal
