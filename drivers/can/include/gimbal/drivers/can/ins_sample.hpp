// Assembles one INS sample from the four INS frames the receiver accepted (docs/protocols/
// can.md, "The INS sample"). The frames of one sample share their validity time; a sample is
// complete when INS_Attitude1, INS_Attitude2 and INS_Rates1 hold the same validity time
// (what the estimator needs: the Euler angles and p, q). INS_Rates2 (r) is added when its
// validity time matches too; otherwise r_valid is false. Each sample is published once, and
// only when it is newer than the last one published.
//
// INS_Rates2 is the last frame of a sample, so on a real bus (about 260 us per frame at
// 500 kbit/s) it often arrives in a later tick than INS_Rates1, after the sample was
// published: complete_r(rx, sample) then adds it to the published sample.
//
// Use: after draining the bus into a GimbalReceiver, call poll(rx); it returns true and fills
// `out` when a new sample completed; while the last sample lacks r, call complete_r(rx, it).
// Pure: no clock, no heap, no hal.
#pragma once

#include <cstdint>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/drivers/can/receiver.hpp"

namespace gimbal::drivers::can {

struct InsSample {
  std::uint64_t validity_time_us = 0;  ///< common time base (receiver's unwrapped tag)
  std::uint64_t rx_time_us = 0;        ///< latest receive time of the frames used
  double roll_rad = 0.0;               ///< C_n_b = R3(heading) R2(pitch) R1(roll)
  double pitch_rad = 0.0;
  double heading_rad = 0.0;
  double p_rad_s = 0.0;  ///< w_b_0_b
  double q_rad_s = 0.0;
  double r_rad_s = 0.0;
  bool r_valid = false;  ///< INS_Rates2 of the same sample was received
  bool attitude_valid = false;
  bool heading_valid = false;
  bool rates_valid = false;
  bool time_synced = false;
  bool aligned = false;
  bool degraded = false;
};

class InsSampleAssembler {
 public:
  /// True when a new complete sample is available (then written to `out`).
  [[nodiscard]] bool poll(const GimbalReceiver& rx, InsSample& out);
  /// True when `s` lacked r and the receiver's INS_Rates2 carries s's validity time: then r,
  /// r_valid and rx_time_us are set in `s`. Otherwise `s` is left as it is.
  [[nodiscard]] static bool complete_r(const GimbalReceiver& rx, InsSample& s);
  [[nodiscard]] std::uint32_t published() const { return published_; }

 private:
  std::uint64_t last_published_us_ = 0;
  bool have_published_ = false;
  std::uint32_t published_ = 0;
};

}  // namespace gimbal::drivers::can
