// The two motor amplifiers (azimuth, elevation): torque commands in N*m.
//
// Contract:
// - Disabled at construction: the outputs are zero until enable(true) succeeds, and again
//   after enable(false) (SAFE mode) or a failed command.
// - set_limits() sets the symmetric limits (finite, > 0, else kInvalidArgument). command()
//   clamps each torque to its limit and counts the clamps; a non-finite torque is
//   kInvalidArgument and the outputs go to zero (never hold a stale torque on bad input).
// - command() before enable(true) returns kNotConfigured and outputs nothing.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

struct TorqueCommand {
  double tau_a_N_m = 0.0;
  double tau_e_N_m = 0.0;
};

struct TorqueCounters {
  std::uint64_t commands = 0;
  std::uint64_t clamped = 0;
  std::uint64_t rejected = 0;
};

class TorqueOutput {
 public:
  virtual ~TorqueOutput() = default;

  [[nodiscard]] Status set_limits(double max_a_N_m, double max_e_N_m) {
    if (!(std::isfinite(max_a_N_m) && std::isfinite(max_e_N_m) && max_a_N_m > 0.0 &&
          max_e_N_m > 0.0)) {
      return std::unexpected(Error::kInvalidArgument);
    }
    max_a_ = max_a_N_m;
    max_e_ = max_e_N_m;
    return {};
  }

  [[nodiscard]] Status enable(bool on) {
    Status s = DoEnable(on);
    enabled_ = on && s.has_value();
    if (!enabled_) {
      last_ = {};
    }
    return s;
  }

  [[nodiscard]] Status command(const TorqueCommand& c) {
    if (!enabled_) {
      return std::unexpected(Error::kNotConfigured);
    }
    if (!std::isfinite(c.tau_a_N_m) || !std::isfinite(c.tau_e_N_m)) {
      ++counters_.rejected;
      last_ = {};
      (void)DoCommand({});
      return std::unexpected(Error::kInvalidArgument);
    }
    const TorqueCommand clamped{std::clamp(c.tau_a_N_m, -max_a_, max_a_),
                                std::clamp(c.tau_e_N_m, -max_e_, max_e_)};
    counters_.clamped +=
        (clamped.tau_a_N_m != c.tau_a_N_m || clamped.tau_e_N_m != c.tau_e_N_m) ? 1U : 0U;
    ++counters_.commands;
    Status s = DoCommand(clamped);
    if (!s) {
      enabled_ = false;  // a failed write disables the outputs (the contract above)
      last_ = {};
    } else {
      last_ = clamped;
    }
    return s;
  }

  [[nodiscard]] bool enabled() const { return enabled_; }
  /// The torque last written (after the limits); zero while disabled or after a failed or
  /// rejected command.
  [[nodiscard]] const TorqueCommand& commanded() const { return last_; }
  [[nodiscard]] const TorqueCounters& counters() const { return counters_; }

 private:
  virtual Status DoEnable(bool on) = 0;
  virtual Status DoCommand(const TorqueCommand& c) = 0;

  double max_a_ = 0.0;
  double max_e_ = 0.0;
  bool enabled_ = false;
  TorqueCommand last_{};
  TorqueCounters counters_{};
};

}  // namespace gimbal::hal
