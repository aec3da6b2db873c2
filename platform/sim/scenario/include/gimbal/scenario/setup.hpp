// Building the scenario's objects from a validated SimConfig, so every runner wires the
// seeds, streams and sample periods the same way.
#pragma once

#include "gimbal/scenario/config.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/encoder_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim {

/// The three sensors, each on its own streams of scenario.seed (random.hpp, StreamId).
struct SensorSuite {
  DtgModel dtg;  ///< sampled every inner period (1 / scenario.inner_rate_hz)
  InsModel ins;
  EncoderModel encoders;
};

/// scenario.motion with the scenario's earth rate switch and latitude.
[[nodiscard]] VehicleMotion make_vehicle_motion(const ScenarioConfig& scenario);
[[nodiscard]] SensorSuite make_sensors(const SimConfig& config);

}  // namespace gimbal::sim
