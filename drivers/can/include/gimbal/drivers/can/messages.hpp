// The gimbal's CAN message set, one struct per message of drivers/can/gimbal.dbc (the single
// source of truth; docs/protocols/can.md). Each struct names its DBC message, identifier and
// period, lists its signals (kSignals, in the order of fields()) and holds SI values: angles in
// rad, rates in rad/s, times in us (integer tags) or s. Bytes 0..1 of every message carry the
// E2E profile-11 CRC and counter, not listed here (gimbal/drivers/can/crc8.hpp).
//
// tests/drivers/can/dbc_crosscheck.py proves with canmatrix that these tables and the DBC
// agree signal by signal.
#pragma once

#include <cstddef>

#include "gimbal/drivers/can/command_messages.hpp"
#include "gimbal/drivers/can/estimator_messages.hpp"
#include "gimbal/drivers/can/ins_messages.hpp"
#include "gimbal/drivers/can/param_messages.hpp"
#include "gimbal/drivers/can/telemetry_messages.hpp"
#include "gimbal/drivers/can/tune_messages.hpp"

namespace gimbal::drivers::can {

template <class... M>
struct MessageList {
  static constexpr std::size_t kSize = sizeof...(M);
};

/// What the gimbal receives, what the host (and a recorder) receives, and everything.
using GimbalRxMessages = MessageList<InsAttitude1, InsAttitude2, InsRates1, InsRates2, CmdMode,
                                     CmdCage, CmdTune, ParamReq>;
using HostRxMessages = MessageList<EstDtg, EstEncoders, EstTime, EstIns, TuneSampleAz, TuneSampleEl,
                                   ParamRsp, TlmAttitude, TlmBias, TlmBiasStd, TlmJoints,
                                   TlmJointRates, TlmStatus, TlmFaults, TlmTiming, TlmTimingMean>;
using AllMessages =
    MessageList<InsAttitude1, InsAttitude2, InsRates1, InsRates2, CmdMode, CmdCage, CmdTune,
                ParamReq, EstDtg, EstEncoders, EstTime, EstIns, TuneSampleAz, TuneSampleEl,
                ParamRsp, TlmAttitude, TlmBias, TlmBiasStd, TlmJoints, TlmJointRates, TlmStatus,
                TlmFaults, TlmTiming, TlmTimingMean>;

}  // namespace gimbal::drivers::can
