// The paper's closed loop (closed_loop.hpp) run through platform/sim and the real drivers:
// the firmware side gets every input through a driver and every output through a hal device.
//
//   plant w_m_0_m -> SimDtgDevice (SPI, byte level) -> DtgDriver        -> q_m, r_m increments
//   joint angles  -> SimEncoderSource (A/B edges)   -> EncoderDriver    -> psi_t, psi_m, theta_m
//   InsModel      -> SimInsNode -> SimCanWire/SimCanNode -> GimbalReceiver -> InsSampleAssembler
//   Stabilizer    -> SimTorqueOutput (hal::TorqueOutput) -> plant torques
//   time          -> SimClock (hal::MonotonicClock), advanced only by this loop
// The estimator (AttitudeBiasEkf), the eq. (4) roll rate, the joint-rate filter and the
// stabilizer are the same classes as in run_closed_loop, and the truth figures (RunSummary)
// are computed the same way from the plant and the motion.
//
// Differences from run_closed_loop (each forced by going through a real device):
// - Boot: the drivers are brought up before scenario t = 0 (kBootSteps inner periods with the
//   gimbal held at its initial state; the DTG needs a few tens of polls (self-test 10 ms) to reach
//   run). Scenario t = 0 is clock time kBootSteps * T. The run fails if the DTG is not running by
//   then.
// - DTG: the device is advanced each inner step with the mean of the true w_m_0_m at the
//   step's two ends (trapezoid), so the sample read at t_k is the increment over
//   [t_k - T, t_k] (the physical DTG's), quantized by the frame's LSB; DtgConfig's own
//   quantization is replaced by it (the device requires quantization_rad_s = 0). The ODR is
//   the inner rate (500, 1000, 2000 or 4000 Hz, else the run is refused), the filter the
//   widest allowed (<= ODR / 4). A step without a valid sample (rejected frame) holds the
//   last good rate for that step (counted in dtg_held_steps).
// - Encoders: kEncoderLines disk lines (4 x 10000 counts per rev: 0.009 deg counts, 0.0026 deg
//   RMS quantization, finer than the paper's 0.05 deg noise), no index: each disk is mounted
//   so that the start angle is a cell centre, and the driver's offset_rad is that cell's
//   lower boundary (docs/drivers/encoder.md, "without index: of the cell at start-up"), so the
//   angles are absolute from the first poll. The readings are unwrapped to continuous angles.
//   EncoderModel's white noise is not applied (the quantization is the encoder error here).
// - INS: the frames carry the quantization of the DBC (0.0055 deg angles, 0.0078 deg/s rates).
//   A sample is fused at the estimator tick of the step it was assembled in (or the next tick).
// - Estimator tick order: at a tick the increments through t_k (this step's DTG sample
//   included) are propagated, then the INS sample received by t_k is fused with the encoder
//   angles of t_k.
// Host-only (tools/), deterministic like run_closed_loop.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <string>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/encoder/encoder_driver.hpp"
#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/torque_output.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::loop {

inline constexpr int kBootSteps = 200;                 ///< driver bring-up before t = 0
inline constexpr std::uint32_t kEncoderLines = 10000;  ///< per encoder disk

/// Faults to inject into a run (times in scenario seconds; each applies at the first inner
/// step at or after its time).
struct DriverFaultPlan {
  std::vector<double> dtg_crc_error_s;   ///< one DTG frame with a corrupted CRC each
  std::vector<double> ins_frame_drop_s;  ///< the next INS_Attitude1 frame is lost on the bus
};

/// What the drivers and devices counted over a run.
struct DriverHealth {
  drivers::dtg::DtgHealth dtg{};
  bool dtg_running_at_end = false;
  std::uint64_t dtg_device_errors = 0;  ///< SimDtgDevice::errors() (misuse of the device)
  std::uint64_t dtg_held_steps = 0;     ///< inner steps (from t = 0) without a valid sample
  drivers::encoder::DriverCounters encoder{};
  std::array<drivers::encoder::ChannelCounters, drivers::encoder::kEncoderCount> encoder_channel{};
  std::uint64_t encoder_invalid_steps = 0;  ///< steps with a reading not valid (angle held)
  drivers::can::RxCounters can_rx{};        ///< GimbalReceiver totals
  hal::CanCounters can_bus{};               ///< the gimbal's CAN node
  std::uint64_t can_frames_dropped_on_wire = 0;
  std::uint64_t ins_samples_sent = 0;
  std::uint64_t ins_samples_assembled = 0;
  std::uint64_t ins_samples_fused = 0;       ///< initialisation included
  std::uint64_t ins_samples_superseded = 0;  ///< assembled but replaced before a tick
  hal::TorqueCounters torque{};

  /// Sum of every fault counter above (0 on a clean run; torque clamps are not faults).
  [[nodiscard]] std::uint64_t fault_count() const;
};

struct DriverRunOutput {
  RunOutput run;  ///< the same figures and series as run_closed_loop
  DriverHealth health;
};

/// Runs one closed-loop simulation through the drivers. Fails like run_closed_loop on a
/// non-finite state, and when a device or driver cannot be set up for the config.
[[nodiscard]] std::expected<DriverRunOutput, std::string> run_closed_loop_through_drivers(
    const sim::SimConfig& config, const RunOptions& options = {},
    const DriverFaultPlan& faults = {});

}  // namespace gimbal::loop
