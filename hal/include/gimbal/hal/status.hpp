// Errors of the hardware abstraction layer: values, never exceptions.
//
// Every hal call that can fail returns Status (Result<void, Error>) or Result<T, Error>
// (gimbal/hal/result.hpp: std::expected, [[nodiscard]] on the type). Pure header: it builds for the
// board, the host and a bare-metal MCU
// (-fno-exceptions: .value() on an error aborts, so callers test has_value() first).
#pragma once

#include <cstdint>
#include <expected>

#include "gimbal/hal/result.hpp"

namespace gimbal::hal {

enum class Error : std::uint8_t {
  kInvalidArgument,  ///< the call's arguments break its contract (size, range, non-finite)
  kNotConfigured,    ///< configure()/enable() has not succeeded yet
  kUnavailable,      ///< the device is missing or was closed (names it in the platform's log)
  kWouldBlock,       ///< non-blocking call with nothing to do now (rx empty, tx queue full)
  kOverflow,         ///< data was lost because a queue or buffer was full (counted)
  kBusOff,           ///< the CAN controller is bus-off
  kIo,               ///< the transfer failed at the bus or the driver below
  kTimeout,          ///< a bounded wait ran out
};

using Status = Result<void, Error>;

[[nodiscard]] constexpr const char* to_string(Error e) {
  switch (e) {
    case Error::kInvalidArgument:
      return "invalid argument";
    case Error::kNotConfigured:
      return "not configured";
    case Error::kUnavailable:
      return "device unavailable";
    case Error::kWouldBlock:
      return "would block";
    case Error::kOverflow:
      return "overflow";
    case Error::kBusOff:
      return "bus-off";
    case Error::kIo:
      return "i/o error";
    case Error::kTimeout:
      return "timeout";
  }
  return "unknown";
}

}  // namespace gimbal::hal
