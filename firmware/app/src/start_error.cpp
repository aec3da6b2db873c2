#include "gimbal/firmware/app/firmware.hpp"

namespace gimbal::fw {

const char* to_string(StartError e) {
  switch (e) {
    case StartError::kBadConfig:
      return "the config was refused";
    case StartError::kEncoderInit:
      return "the encoder driver refused its config or its lines";
    case StartError::kStabilizer:
      return "the stabilizer refused its config or the gimbal model";
    case StartError::kEstimator:
      return "the estimator refused its config";
    case StartError::kGuidance:
      return "guidance refused its config";
    case StartError::kHealth:
      return "the health monitor refused its config";
    case StartError::kScheduler:
      return "the scheduler refused the rates";
    case StartError::kTorqueLimits:
      return "the amplifiers refused the torque limits";
    case StartError::kCanFilters:
      return "the CAN bus refused the receive filters";
  }
  return "unknown start error";
}

}  // namespace gimbal::fw
