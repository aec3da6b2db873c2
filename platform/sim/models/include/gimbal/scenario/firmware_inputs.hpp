// What a model-level world hands the firmware's steps: its simulated seconds on the steps'
// ns time base, an INS message as an estimator fix, and one inner tick's inputs from the
// sensor models (the model-level closed loop and the Cortex-M7 self-test, docs/architecture.md).
// Header-only, portable: no heap.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"
#include "gimbal/firmware/inner_loop/inner_loop_step.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim {

/// Simulation seconds to the steps' ns time base (the same mapping for the step times and the
/// INS validity times, so that a message valid at a tick is valid at that step).
[[nodiscard]] inline std::uint64_t to_ns(double t_s) {
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

[[nodiscard]] inline fw::InsFix fix_of(const InsSample& m) {
  return {.attitude = {m.roll_rad, m.pitch_rad, m.yaw_rad},
          .validity_ns = to_ns(m.validity_time_s),
          .rx_ns = to_ns(m.receive_time_s)};
}

/// One inner tick of STABILIZE with the torque on: the DTG reading, the encoders and the
/// latest INS message's p, q (none before the first message).
[[nodiscard]] inline fw::InnerLoopInput inner_input(std::uint64_t dt_ns, double t_s,
                                                    const DtgReading& gyro,
                                                    const est::JointAngles& encoders,
                                                    const std::optional<InsSample>& latest_ins,
                                                    bool bias_correction) {
  fw::InnerLoopInput in;
  in.dt_ns = dt_ns;
  in.time_s = t_s;
  in.dtg_q_rad_s = gyro.q_m_rad_s;
  in.dtg_r_rad_s = gyro.r_m_rad_s;
  in.joints = encoders;
  in.ins.rates_valid = latest_ins.has_value();
  if (latest_ins) {
    in.ins.p_rad_s = latest_ins->w_b_0_b_rad_s.x();
    in.ins.q_rad_s = latest_ins->w_b_0_b_rad_s.y();
  }
  in.bias_correction = bias_correction;
  return in;
}

}  // namespace gimbal::sim
