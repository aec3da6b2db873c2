// The joint-rate filter moved to control/ (the firmware's inner loop uses it too); the
// closed-loop runners keep their names for it.
#pragma once

#include "gimbal/control/joint_rate_filter.hpp"

namespace gimbal::loop {

using ctl::JointRateEstimate;
using ctl::JointRateFilter;
using ctl::kJointRateCutoff_hz;

}  // namespace gimbal::loop
