// SimTorqueOutput: the two motor amplifiers of a simulation (hal::TorqueOutput). The firmware
// commands it through the hal contract (limits, enable, clamping, rejection of non-finite
// torques); the simulation reads applied() each step and feeds it to the plant.
//
// applied() is the last command the amplifiers accepted while enabled, and zero when they are
// disabled (never enabled, enable(false), or a failed or rejected command: the hal base then
// disables them), so a stale torque is never held.
//
// Test face: fail_next_commands(n) makes the next n writes fail at the "bus" (kIo); the hal
// base then disables the outputs until enable(true) again.
#pragma once

#include <cstdint>

#include "gimbal/hal/torque_output.hpp"

namespace gimbal::sim {

class SimTorqueOutput final : public hal::TorqueOutput {
 public:
  /// The torque the amplifiers apply now (N*m): zero unless enabled.
  [[nodiscard]] hal::TorqueCommand applied() const {
    return enabled() ? applied_ : hal::TorqueCommand{};
  }
  void fail_next_commands(std::uint32_t n) { fail_pending_ += n; }
  /// Writes that reached DoCommand (accepted, zeroing or failed).
  [[nodiscard]] std::uint64_t writes() const { return writes_; }
  [[nodiscard]] std::uint64_t failed_writes() const { return failed_writes_; }

 private:
  hal::Status DoEnable(bool on) override;
  hal::Status DoCommand(const hal::TorqueCommand& c) override;

  hal::TorqueCommand applied_{};
  std::uint32_t fail_pending_ = 0;
  std::uint64_t writes_ = 0;
  std::uint64_t failed_writes_ = 0;
};

}  // namespace gimbal::sim
