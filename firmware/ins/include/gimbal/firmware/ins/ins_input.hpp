// The INS input of the firmware: what the host vehicle's INS said, and whether it still holds.
//
// After each CAN drain, poll() takes the sample the assembler completed (at INS_Rates1) and
// queues its attitude for the estimator step when its validity bits allow fusion. INS_Rates2
// (r) is the last frame of a sample and often comes a tick later: poll() then adds it to the
// sample already taken, and the newest r is held within the INS timeout for guidance.
//
// at(now) is what the inner loop may use now: p, q for eq. (4) while fresh and valid, r for
// guidance's base-motion feed-forward, and the attitude (C_n_b) while fresh and usable.
//
// Portable: no heap, no clock (now comes in), no exceptions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/containers/fixed_ring.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"

namespace gimbal::fw {

struct InsInputCounters {
  std::uint64_t samples = 0;          ///< complete samples assembled
  std::uint64_t unusable = 0;         ///< samples whose validity bits forbid fusion
  std::uint64_t queue_overflows = 0;  ///< attitudes dropped before the estimator saw them
};

/// The INS as the inner loop may use it at one instant.
struct InsNow {
  bool fresh = false;        ///< a sample was received within the timeout
  bool rates_valid = false;  ///< fresh, and its p, q are valid
  double p_rad_s = 0.0;      ///< w_b_0_b; 0 unless rates_valid
  double q_rad_s = 0.0;
  double r_rad_s = 0.0;         ///< the newest INS_Rates2 within the timeout; 0 without
  bool attitude_valid = false;  ///< fresh, and usable for fusion (attitude, heading, time sync)
  est::Mat3 C_n_b = est::Mat3::Identity();  ///< from the Euler angles while attitude_valid
};

class InsInput {
 public:
  static constexpr std::size_t kQueue = 8;

  /// Forgets every sample; timeout_ns: a sample older than this is not fresh.
  void reset(std::uint64_t timeout_ns);

  /// After a CAN drain into rx: a newly assembled sample, and a late r for the last one.
  void poll(const drivers::can::GimbalReceiver& rx);

  /// What the inner loop may use at now_ns.
  [[nodiscard]] InsNow at(std::uint64_t now_ns) const;
  /// The last sample was received within the timeout at now_ns.
  [[nodiscard]] bool fresh(std::uint64_t now_ns) const;

  /// The attitudes queued since the last clear, in arrival order (the estimator step's fixes).
  [[nodiscard]] std::span<const InsFix> fixes() { return queue_.contiguous(); }
  void clear_fixes() { queue_.clear(); }

  [[nodiscard]] bool seen() const { return have_sample_; }
  /// The last complete sample (valid once seen()).
  [[nodiscard]] const drivers::can::InsSample& latest() const { return latest_; }
  [[nodiscard]] std::uint64_t last_rx_ns() const { return last_rx_ns_; }
  /// The latest sample may be fused: attitude and heading valid, time synchronized.
  [[nodiscard]] bool latest_usable() const { return have_sample_ && usable(latest_); }
  [[nodiscard]] const InsInputCounters& counters() const { return counters_; }

  [[nodiscard]] static bool usable(const drivers::can::InsSample& s) {
    return s.attitude_valid && s.heading_valid && s.time_synced;
  }
  /// INS frames the receiver refused (CRC, counter, range, length), over the four INS frames.
  [[nodiscard]] static std::uint64_t rejected_total(const drivers::can::GimbalReceiver& rx);

 private:
  [[nodiscard]] bool within_timeout(std::uint64_t rx_ns, std::uint64_t now_ns) const {
    return now_ns >= rx_ns && now_ns - rx_ns <= timeout_ns_;
  }
  std::uint64_t timeout_ns_ = 0;
  drivers::can::InsSampleAssembler assembler_;
  drivers::can::InsSample latest_{};
  bool have_sample_ = false;
  std::uint64_t last_rx_ns_ = 0;
  // The newest r, held while a newer sample waits for its own INS_Rates2.
  double r_rad_s_ = 0.0;
  std::uint64_t r_rx_ns_ = 0;
  bool have_r_ = false;
  FixedRing<InsFix, kQueue> queue_;  ///< drop-oldest
  InsInputCounters counters_{};
};

}  // namespace gimbal::fw
