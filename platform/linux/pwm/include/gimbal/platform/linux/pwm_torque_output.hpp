// hal::TorqueOutput over the Linux PWM sysfs interface: one PWM channel per amplifier,
// /sys/class/pwm/pwmchipN/pwmM/{period,duty_cycle,enable}.
//
// Sign convention (chosen for this project): 50%-centred duty, no direction line.
//   duty_ns = period_ns * (1/2 + tau / (2 * full_scale_N_m)), clamped to [0, period_ns],
// so 50% is zero torque, 100% is +full_scale_N_m and 0% is -full_scale_N_m (the input of an
// amplifier in "PWM +-" / locked-antiphase mode). `inverted` flips the sign for a motor wired
// the other way. A direction GPIO was not chosen: it adds a second line that must change in
// step with the duty, and the GPIO lines here are the encoder inputs.
//
// Behaviour:
// - open(): each chip folder must exist (else kUnavailable, error_message() names it); a
//   channel not yet exported is exported (write M to pwmchipN/export). The channel is left
//   disabled with period_ns and a 50% duty (zero torque).
// - enable(true): 50% duty, then enable=1 on both; enable(false): 50% duty, then enable=0.
// - command(): writes both duty cycles. A failed write is kIo, and both channels are then
//   disabled (best effort), so no stale torque is held.
// - sysfs_root is configurable so tests run against a fake tree of plain files. Every value
//   is written as "<decimal>\n" at offset 0, as sysfs expects; a plain file's first line is the
//   value last written.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "gimbal/hal/status.hpp"
#include "gimbal/hal/torque_output.hpp"

namespace gimbal::platform::linux_os {

struct PwmChannelConfig {
  unsigned chip = 0;
  unsigned channel = 0;
  std::uint64_t period_ns = 50'000;  ///< 20 kHz, above hearing
  double full_scale_N_m = 1.0;       ///< torque at 100% duty (and minus it at 0%), > 0
  bool inverted = false;
};

struct PwmTorqueConfig {
  std::string sysfs_root = "/sys/class/pwm";
  PwmChannelConfig azimuth{};
  PwmChannelConfig elevation{};
};

/// Duty cycle in ns for a torque on a channel (the convention above). Pure.
[[nodiscard]] std::uint64_t duty_ns_for(double tau_N_m, const PwmChannelConfig& channel);

class PwmTorqueOutput final : public hal::TorqueOutput {
 public:
  explicit PwmTorqueOutput(PwmTorqueConfig config);
  ~PwmTorqueOutput() override;
  PwmTorqueOutput(const PwmTorqueOutput&) = delete;
  PwmTorqueOutput& operator=(const PwmTorqueOutput&) = delete;

  [[nodiscard]] hal::Status open();
  void close();
  [[nodiscard]] bool is_open() const { return channels_[0].duty_fd >= 0; }
  /// Why the last call failed, naming the sysfs file.
  [[nodiscard]] const std::string& error_message() const { return error_message_; }

 private:
  struct Channel {
    PwmChannelConfig config{};
    std::string dir;  ///< <root>/pwmchipN/pwmM
    int duty_fd = -1;
    int enable_fd = -1;
  };

  hal::Status DoEnable(bool on) override;
  hal::Status DoCommand(const hal::TorqueCommand& c) override;

  hal::Status open_channel(Channel& ch);
  hal::Status write_fd(int fd, std::uint64_t value, const std::string& what);
  hal::Status write_file(const std::string& path, std::uint64_t value);
  hal::Status fail(hal::Error error, const std::string& what, int err);

  PwmTorqueConfig config_;
  std::array<Channel, 2> channels_{};  ///< azimuth, elevation
  std::string error_message_;
};

}  // namespace gimbal::platform::linux_os
