// The telemetry publisher: packs what the firmware knows into its CAN frames and sends them
// (docs/protocols/can.md).
//
//   publish()                  GMB_TlmAttitude, Bias, BiasStd, Joints, JointRates, Status,
//                              Faults, Timing, TimingMean (the telemetry task, 50 Hz)
//   publish_estimator_inputs() GMB_EstDtg, EstEncoders, EstTime, EstIns: what one estimator
//                              step took, so that `gimbal-replay estimator` can replay it
//   publish_tune_sample()      GMB_TuneSampleAz or El: one inner tick of a tuning run. Its E2E
//                              counter is the tick's index on the inner grid (mod 15), not
//                              the frames sent: a tick the scheduler skipped is a gap in the
//                              counters, as a frame lost on the bus is, so a capture's reader
//                              places every sample on the time grid (docs/tuning.md)
//
// Counters of the frames sent and refused are kept here. Portable: no heap, no clock.
#pragma once

#include <cstdint>

#include "gimbal/control/joint_rate_filter.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/tune_messages.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"
#include "gimbal/firmware/scheduler/timing_stats.hpp"
#include "gimbal/hal/can_bus.hpp"

namespace gimbal::fw {

/// One estimator step as the GMB_Est* frames carry it.
struct EstimatorInputs {
  std::uint32_t step = 0;  ///< the step's index (sent modulo 16)
  std::uint64_t step_ns = 0;
  est::RateIncrement increment{};  ///< the DTG axes (y, z) and the time it covers
  est::JointAngles encoders{};     ///< continuous joint angles at the step
  bool fused = false;              ///< an INS attitude was aligned on or fused
  std::uint64_t fix_validity_ns = 0;
  std::uint64_t fix_rx_ns = 0;
};

/// What one telemetry frame set says.
struct TelemetrySnapshot {
  const est::AttitudeBiasEkf* ekf = nullptr;  ///< required
  est::JointAngles encoders{};
  double psi_t_rate_rad_s = 0.0;
  ctl::JointRateEstimate joint_rates{};
  std::uint32_t mode = 0;
  HealthFlags flags{};
  bool aligned = false;
  bool hold_active = false;
  bool param_store_fault = false;  ///< the saved parameters were not used
  bool earth_fixed = false;
  std::uint32_t last_cmd_result = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t uptime_ns = 0;
  const HealthCounters* health = nullptr;  ///< required
  std::uint64_t ins_rejects = 0;
  std::uint64_t can_rx_rejects = 0;
  std::uint64_t overruns = 0;
  const TimingStats* inner_exec = nullptr;      ///< required
  const TimingStats* estimator_exec = nullptr;  ///< required
  const TimingStats* lateness = nullptr;        ///< required
};

struct TelemetryCounters {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_failures = 0;  ///< frames the bus refused (queue full, bus-off)
};

class TelemetryPublisher {
 public:
  void publish(hal::CanBus& bus, const TelemetrySnapshot& s);
  void publish_estimator_inputs(hal::CanBus& bus, const EstimatorInputs& in);
  /// tick_index: the inner tick's index on the scheduler's grid (skipped ticks count).
  void publish_tune_sample(hal::CanBus& bus, bool azimuth, const drivers::can::TuneSample& s,
                           std::uint64_t tick_index);
  /// A parameter service response (GMB_ParamRsp), with its own rolling counter.
  void publish_param_response(hal::CanBus& bus, const drivers::can::ParamRsp& r);
  [[nodiscard]] const TelemetryCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = TelemetryCounters{}; }

 private:
  template <class Msg>
  void send(hal::CanBus& bus, const Msg& m);
  void count(bool sent);

  drivers::can::GimbalTransmitter transmitter_;
  TelemetryCounters counters_{};
};

}  // namespace gimbal::fw
