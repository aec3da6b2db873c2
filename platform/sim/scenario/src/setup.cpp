#include "gimbal/scenario/setup.hpp"

namespace gimbal::sim {

VehicleMotion make_vehicle_motion(const ScenarioConfig& scenario) {
  return {scenario.motion, scenario.motion_track, scenario.earth_rate_enabled,
          scenario.latitude_rad};
}

SensorSuite make_sensors(const SimConfig& config) {
  const std::uint64_t seed = config.scenario.seed;
  return SensorSuite{DtgModel(config.sensors.dtg, inner_period_s(config.scenario), seed),
                     InsModel(config.sensors.ins, seed),
                     EncoderModel(config.sensors.encoders, seed)};
}

}  // namespace gimbal::sim
