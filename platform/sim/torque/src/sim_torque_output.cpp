#include "gimbal/platform/sim/sim_torque_output.hpp"

namespace gimbal::sim {

hal::Status SimTorqueOutput::DoEnable(bool on) {
  if (!on) {
    applied_ = {};
  }
  return {};
}

hal::Status SimTorqueOutput::DoCommand(const hal::TorqueCommand& c) {
  ++writes_;
  if (fail_pending_ > 0) {
    --fail_pending_;
    ++failed_writes_;
    applied_ = {};
    return std::unexpected(hal::Error::kIo);
  }
  applied_ = c;
  return {};
}

}  // namespace gimbal::sim
