// Helpers of the SimDtgDevice tests: a command frame's bytes, and one transfer's raw answer.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "gimbal/platform/sim/sim_dtg_device.hpp"

namespace gimbal::sim::test {

using Bytes = std::array<std::uint8_t, drivers::dtg::kFrameBytes>;

inline Bytes command(drivers::dtg::Cmd cmd, drivers::dtg::Reg reg = drivers::dtg::Reg::kWhoAmI,
                     std::uint16_t value = 0) {
  Bytes b{};
  drivers::dtg::encode_command(drivers::dtg::Command{cmd, static_cast<std::uint8_t>(reg), value},
                               b);
  return b;
}

/// The bytes the device answers a transfer of tx with (the transfer must succeed).
inline Bytes transfer(SimDtgDevice& dev, const Bytes& tx) {
  Bytes rx{};
  EXPECT_TRUE(dev.transfer(tx, rx).has_value());
  return rx;
}

}  // namespace gimbal::sim::test
