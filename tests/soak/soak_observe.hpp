// The fault soak's view of one tick (soak_invariants.hpp's TickObservation): taken from the
// firmware (its state, modes, health, counters), from its telemetry as a host receives it on
// the board's host node, and from the board's truth (joint angles, what the DTG, the encoders
// and the CPU were made to do, whether any fault is active or pending).
#pragma once

#include <array>
#include <cstdint>

#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/lockstep/fault_injector.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "soak_invariants.hpp"

namespace gimbal::soak {

/// The documented fatal conditions of this firmware config.
[[nodiscard]] FatalLimits fatal_limits(const fw::FirmwareConfig& c);

class Observer {
 public:
  /// settle_s: a fault's last action at least this long ago before a tick is quiet.
  Observer(sim::lockstep::SimBoard& board, double recovery_s, double settle_s = 0.05);

  /// Fills o (reusing its storage) for the tick that just ran at scenario time t_s.
  void observe(double t_s, const fw::Firmware& f, sim::lockstep::SimBoard& b,
               const sim::lockstep::FaultInjector& faults, TickObservation& o);

 private:
  void observe_counters(const fw::Firmware& f, TickObservation& o) const;
  void observe_joints(const fw::Firmware& f, sim::lockstep::SimBoard& b, TickObservation& o);
  /// Largest error of the joints not excused (Taint) between a joint triple and the truth.
  [[nodiscard]] double judged_error(const est::JointAngles& a, const est::JointAngles& truth) const;
  void observe_telemetry(double t_s, sim::lockstep::SimBoard& b, const fw::Firmware& f,
                         TelemetryView& v);
  [[nodiscard]] bool quiet(double t_s, sim::lockstep::SimBoard& b,
                           const sim::lockstep::FaultInjector& faults) const;

  double recovery_s_;
  double settle_s_;
  std::uint64_t lateness_sum_ns_ = 0;
  std::uint64_t lateness_count_ = 0;
  drivers::can::HostReceiver host_rx_;
  drivers::can::RxCounters host_seen_{};
  std::uint32_t status_updates_ = 0;
  std::uint32_t joints_updates_ = 0;
  std::uint32_t faults_updates_ = 0;
  std::uint64_t tx_failures_seen_ = 0;  ///< the firmware's tx_failures
  double unsent_at_s_ = -1e300;         ///< when they last grew
  std::uint64_t encoder_overflows_ = 0;
  std::uint64_t encoder_storm_steps_ = 0;
  /// Per joint: an injection that may have cost counts, not yet flagged by the decoder (its
  /// channel's fault count has not grown since): the error is one nothing could know of.
  struct Taint {
    std::uint64_t disturbances = 0;
    std::uint64_t faults = 0;  ///< the decoder's count at the last tick
    bool undetected = false;
  };
  std::array<Taint, 3> taint_{};
};

}  // namespace gimbal::soak
