// The fault schedule of a run: faults at scenario times, each with a kind and its parameters
// (the TOML [faults] section: docs/config.md, "[faults]"; what each does to the firmware:
// docs/firmware/faults.md). platform/sim/lockstep's FaultInjector applies it to the simulated board
// in the lock-step runs and in gimbal-fw-sim.
//
// Timing: an event applies before the first tick at or after its time_s (scenario time, t = 0
// at the tick the firmware first enables the amplifiers); events at the same time apply in the
// schedule's order. Window kinds act over [time_s, time_s + duration_s); counted kinds act on
// the next `count` frames, edges, pulses or ticks after their time.
//
// Bounds: at most kMaxFaultEvents events, at most kMaxConcurrentFloods CAN floods at once;
// every number is checked by validate_faults() (the loader runs it; messages name the key,
// e.g. "faults.event[3].width_us"). The structs hold SI units (s, Hz); the TOML keys carry
// their unit (width_us, delay_ms, ...).
// Host-only (tools/): std::vector, std::string in errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gimbal::sim {

enum class FaultKind : std::uint8_t {
  // DTG (SimDtgDevice): `count` frames (samples for drop), or a window (stuck).
  kDtgCrc,      ///< one CRC bit flipped
  kDtgGlitch,   ///< 20 random bytes instead of the frame
  kDtgAllZero,  ///< MISO stuck low
  kDtgAllOne,   ///< MISO floating high
  kDtgRepeat,   ///< the previous frame again (the device failed to latch)
  kDtgDrop,     ///< the device loses samples: its counter skips
  kDtgStuck,    ///< window: every transfer returns the last frame
  // Encoders (SimEncoderSource), on one joint.
  kEncoderGlitch,         ///< `count` ticks with one pulse of width_s on `line`
  kEncoderIllegal,        ///< the next `count` A/B edges, each with crosstalk on the other line
  kEncoderStorm,          ///< `pulses` pulses every period_s on `line`, each tick of the window
  kEncoderLostEdges,      ///< the next `count` A/B edges change the line but are not seen
  kEncoderIndexSpurious,  ///< `count` ticks with one index pulse of width_s
  kEncoderIndexMissing,   ///< the next `count` index pulses are not seen
  // CAN (SimCanWire, SimCanNode), on frames with (id & id_mask) == (can_id & id_mask).
  kCanDrop,       ///< the next `count` frames are lost
  kCanDelay,      ///< the next `count` frames arrive delay_s late
  kCanCorrupt,    ///< the next `count` frames get byte_index XOR xor_mask
  kCanDuplicate,  ///< the next `count` frames arrive twice
  kCanFlood,      ///< window: frames of can_id (zero payload) at rate_hz to every node
  kCanBusOff,     ///< the gimbal's controller goes bus-off; no recovery before duration_s
  // INS (SimInsNode, SimBoard).
  kInsSilence,        ///< window: the INS sends nothing
  kInsStale,          ///< window: the time tags are age_s older than the samples
  kInsFrozenCounter,  ///< window: the E2E rolling counters do not advance
  // CPU (SimCpu in lock-step; a busy wait in real time).
  kCpuStall,  ///< `count` ticks in a row, each woken stall_s late (no task runs meanwhile)
};
inline constexpr std::size_t kFaultKindCount = 23;

enum class FaultJoint : std::uint8_t { kBase, kAzimuth, kElevation };  ///< psi_t, psi_m, theta_m
enum class FaultLine : std::uint8_t { kA, kB, kIndex };

/// What a kind acts on.
enum class FaultTarget : std::uint8_t { kDtg, kEncoder, kCan, kIns, kCpu };

struct FaultEvent {
  double time_s = 0.0;
  FaultKind kind = FaultKind::kDtgCrc;
  std::uint32_t count = 1;  ///< frames, samples, edges, pairs, pulses or ticks (see the kind)
  double duration_s = 0.0;  ///< window kinds; storm 0: one tick; bus-off 0: none beyond one
  FaultJoint joint = FaultJoint::kBase;
  FaultLine line = FaultLine::kA;
  double width_s = 2e-6;         ///< glitch and spurious-index pulse width
  std::uint32_t pulses = 200;    ///< storm pulses per tick
  double period_s = 2e-6;        ///< storm pulse period
  std::uint16_t can_id = 0x100;  ///< 11-bit identifier
  std::uint16_t can_id_mask = 0x7FF;
  double delay_s = 0.01;
  std::uint8_t byte_index = 2;
  std::uint8_t xor_mask = 0x01;
  double rate_hz = 5000.0;  ///< flood frames per second
  std::uint8_t e2e = 0;     ///< flood: 1 = each frame E2E-protected with a rolling counter
  double age_s = 0.02;      ///< INS time-tag lag
  double stall_s = 0.001;   ///< CPU stall per tick
  bool operator==(const FaultEvent&) const = default;
};

inline constexpr std::size_t kMaxFaultEvents = 1024;
inline constexpr std::size_t kMaxConcurrentFloods = 8;

struct FaultSchedule {
  std::vector<FaultEvent> events;
  bool operator==(const FaultSchedule&) const = default;
};

/// The kind's name in TOML ("dtg_crc", ...).
[[nodiscard]] std::string_view to_string(FaultKind kind);
[[nodiscard]] std::optional<FaultKind> fault_kind_from_string(std::string_view name);
[[nodiscard]] FaultTarget target_of(FaultKind kind);
/// Kinds that act over [time_s, time_s + duration_s).
[[nodiscard]] bool is_window(FaultKind kind);
/// One line per event ("1.500 s dtg_crc count=3"), for reports and for a soak's reproduction.
[[nodiscard]] std::string describe(const FaultEvent& event);

/// Every number in range, the event count and the flood overlap within their bounds; the
/// errors (one per line) name "faults.event[i].<key>" in its TOML unit.
[[nodiscard]] std::expected<void, std::string> validate_faults(const FaultSchedule& schedule);

}  // namespace gimbal::sim
