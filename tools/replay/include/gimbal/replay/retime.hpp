// Retiming a capture for real-time replay (gimbal-replay retime): canplayer plays a capture
// with its own timing (each frame at its log time minus the first frame's, after it starts),
// but the INS frames also carry their validity time, as a 20-bit time tag on the gimbal's
// clock, which a gimbal now running at another time would reject as stale or future. Retiming
// moves the scenario epoch of the capture (its `scenario_epoch_us` header) to a new one on
// this machine's CLOCK_MONOTONIC: every frame's time and every INS time tag move by the same
// amount (the frame re-encoded with its own counter and a new CRC). The gimbal's own frames
// (telemetry, estimator inputs) are dropped unless keep_all: the replay plays what the
// gimbal receives. A lead-in frame (identifier 0x7F0, which no gimbal filter passes) at
// lead_in_us starts canplayer's clock (gimbal-replay retime writes it itself, stamped as
// late as it can) (docs/tools/replay.md, "Real-time replay"). Host-only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "gimbal/replay/capture_input.hpp"

namespace gimbal::replay {

inline constexpr std::uint32_t kLeadInId = 0x7F0;

struct RetimeOptions {
  std::uint64_t old_epoch_us = 0;           ///< the capture's scenario epoch (its header)
  std::uint64_t new_epoch_us = 0;           ///< where scenario t = 0 falls now
  std::optional<std::uint64_t> lead_in_us;  ///< time of the lead-in frame (none if empty)
  bool keep_all = false;
  std::string iface = "can0";
};

struct RetimeResult {
  std::string log;  ///< the retimed capture (candump -l lines)
  std::uint64_t frames = 0;
  std::uint64_t retagged = 0;  ///< INS frames whose time tag moved
  std::uint64_t dropped = 0;   ///< the gimbal's own frames (not keep_all)
  std::uint64_t refused = 0;   ///< before the new clock's zero, or not decodable
};

[[nodiscard]] RetimeResult retime(const LoadedCapture& capture, const RetimeOptions& options);

}  // namespace gimbal::replay
