// The one list of the [faults] keys (internal): which keys each kind takes, which it needs, and
// every key's TOML name, unit and range. The TOML reader and writer (fault_schedule_toml.cpp)
// and the validator (fault_schedule.cpp) read it, so the three cannot disagree about a key.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "gimbal/config/format.hpp"
#include "gimbal/scenario/fault_schedule.hpp"

namespace gimbal::sim::detail {

/// Key bits.
enum FaultKey : std::uint32_t {
  kKeyCount = 1U << 0U,
  kKeyDuration = 1U << 1U,
  kKeyJoint = 1U << 2U,
  kKeyLine = 1U << 3U,
  kKeyWidth = 1U << 4U,
  kKeyPulses = 1U << 5U,
  kKeyPeriod = 1U << 6U,
  kKeyId = 1U << 7U,
  kKeyIdMask = 1U << 8U,
  kKeyDelay = 1U << 9U,
  kKeyByte = 1U << 10U,
  kKeyXor = 1U << 11U,
  kKeyRate = 1U << 12U,
  kKeyAge = 1U << 13U,
  kKeyStall = 1U << 14U,
  kKeyE2e = 1U << 15U,
};

struct FaultKindSpec {
  FaultKind kind;
  std::string_view name;
  FaultTarget target;
  bool window;             ///< acts over [time_s, time_s + duration_s); duration_s > 0 needed
  std::uint32_t keys;      ///< keys it takes besides time_s and kind
  std::uint32_t required;  ///< of which it needs
};

inline constexpr std::uint32_t kCanMatch = kKeyId | kKeyIdMask | kKeyCount;

/// In FaultKind order.
inline constexpr std::array<FaultKindSpec, kFaultKindCount> kFaultKinds = {{
    {FaultKind::kDtgCrc, "dtg_crc", FaultTarget::kDtg, false, kKeyCount, 0},
    {FaultKind::kDtgGlitch, "dtg_glitch", FaultTarget::kDtg, false, kKeyCount, 0},
    {FaultKind::kDtgAllZero, "dtg_all_zero", FaultTarget::kDtg, false, kKeyCount, 0},
    {FaultKind::kDtgAllOne, "dtg_all_one", FaultTarget::kDtg, false, kKeyCount, 0},
    {FaultKind::kDtgRepeat, "dtg_repeat", FaultTarget::kDtg, false, kKeyCount, 0},
    {FaultKind::kDtgDrop, "dtg_drop", FaultTarget::kDtg, false, kKeyCount, 0},
    {FaultKind::kDtgStuck, "dtg_stuck", FaultTarget::kDtg, true, kKeyDuration, kKeyDuration},
    {FaultKind::kEncoderGlitch, "encoder_glitch", FaultTarget::kEncoder, false,
     kKeyJoint | kKeyLine | kKeyWidth | kKeyCount, kKeyJoint},
    {FaultKind::kEncoderIllegal, "encoder_illegal", FaultTarget::kEncoder, false,
     kKeyJoint | kKeyCount, kKeyJoint},
    {FaultKind::kEncoderStorm, "encoder_storm", FaultTarget::kEncoder, false,
     kKeyJoint | kKeyLine | kKeyPulses | kKeyPeriod | kKeyDuration, kKeyJoint},
    {FaultKind::kEncoderLostEdges, "encoder_lost_edges", FaultTarget::kEncoder, false,
     kKeyJoint | kKeyCount, kKeyJoint},
    {FaultKind::kEncoderIndexSpurious, "encoder_index_spurious", FaultTarget::kEncoder, false,
     kKeyJoint | kKeyWidth | kKeyCount, kKeyJoint},
    {FaultKind::kEncoderIndexMissing, "encoder_index_missing", FaultTarget::kEncoder, false,
     kKeyJoint | kKeyCount, kKeyJoint},
    {FaultKind::kCanDrop, "can_drop", FaultTarget::kCan, false, kCanMatch, kKeyId},
    {FaultKind::kCanDelay, "can_delay", FaultTarget::kCan, false, kCanMatch | kKeyDelay,
     kKeyId | kKeyDelay},
    {FaultKind::kCanCorrupt, "can_corrupt", FaultTarget::kCan, false,
     kCanMatch | kKeyByte | kKeyXor, kKeyId},
    {FaultKind::kCanDuplicate, "can_duplicate", FaultTarget::kCan, false, kCanMatch, kKeyId},
    {FaultKind::kCanFlood, "can_flood", FaultTarget::kCan, true,
     kKeyId | kKeyRate | kKeyDuration | kKeyE2e, kKeyRate | kKeyDuration},
    {FaultKind::kCanBusOff, "can_bus_off", FaultTarget::kCan, false, kKeyDuration, 0},
    {FaultKind::kInsSilence, "ins_silence", FaultTarget::kIns, true, kKeyDuration, kKeyDuration},
    {FaultKind::kInsStale, "ins_stale", FaultTarget::kIns, true, kKeyDuration | kKeyAge,
     kKeyDuration | kKeyAge},
    {FaultKind::kInsFrozenCounter, "ins_frozen_counter", FaultTarget::kIns, true, kKeyDuration,
     kKeyDuration},
    {FaultKind::kCpuStall, "cpu_stall", FaultTarget::kCpu, false, kKeyStall | kKeyCount, kKeyStall},
}};

[[nodiscard]] constexpr const FaultKindSpec& spec_of(FaultKind k) {
  return kFaultKinds[static_cast<std::size_t>(k)];
}

/// A number key: TOML value * unit = the struct's SI value; valid in (lo, hi] (lo_open) or
/// [lo, hi].
struct FaultNumberKey {
  FaultKey bit;
  std::string_view name;
  double FaultEvent::*field;
  double unit;
  double lo;
  double hi;
  bool lo_open;
};

inline constexpr double kMaxTimeS = 1e7;

inline constexpr std::array<FaultNumberKey, 7> kFaultNumbers = {{
    {kKeyDuration, "duration_s", &FaultEvent::duration_s, 1.0, 0.0, kMaxTimeS, false},
    {kKeyWidth, "width_us", &FaultEvent::width_s, 1e-6, 0.0, 1000.0, true},
    {kKeyPeriod, "period_us", &FaultEvent::period_s, 1e-6, 0.0, 1000.0, true},
    {kKeyDelay, "delay_ms", &FaultEvent::delay_s, 1e-3, 0.0, 10000.0, true},
    {kKeyRate, "rate_hz", &FaultEvent::rate_hz, 1.0, 0.0, 10000.0, true},
    {kKeyAge, "age_ms", &FaultEvent::age_s, 1e-3, 0.0, 500.0, true},
    {kKeyStall, "stall_ms", &FaultEvent::stall_s, 1e-3, 0.0, 10000.0, true},
}};

/// An integer key, valid in [lo, hi].
struct FaultIntegerKey {
  FaultKey bit;
  std::string_view name;
  std::int64_t lo;
  std::int64_t hi;
  std::int64_t (*get)(const FaultEvent&);
  void (*set)(FaultEvent&, std::int64_t);
};

inline constexpr std::array<FaultIntegerKey, 7> kFaultIntegers = {{
    {kKeyCount, "count", 1, 1'000'000, [](const FaultEvent& e) -> std::int64_t { return e.count; },
     [](FaultEvent& e, std::int64_t v) { e.count = static_cast<std::uint32_t>(v); }},
    {kKeyPulses, "pulses", 1, 10'000, [](const FaultEvent& e) -> std::int64_t { return e.pulses; },
     [](FaultEvent& e, std::int64_t v) { e.pulses = static_cast<std::uint32_t>(v); }},
    {kKeyId, "id", 0, 0x7FF, [](const FaultEvent& e) -> std::int64_t { return e.can_id; },
     [](FaultEvent& e, std::int64_t v) { e.can_id = static_cast<std::uint16_t>(v); }},
    {kKeyIdMask, "id_mask", 0, 0x7FF,
     [](const FaultEvent& e) -> std::int64_t { return e.can_id_mask; },
     [](FaultEvent& e, std::int64_t v) { e.can_id_mask = static_cast<std::uint16_t>(v); }},
    {kKeyByte, "byte", 0, 7, [](const FaultEvent& e) -> std::int64_t { return e.byte_index; },
     [](FaultEvent& e, std::int64_t v) { e.byte_index = static_cast<std::uint8_t>(v); }},
    {kKeyXor, "xor", 1, 0xFF, [](const FaultEvent& e) -> std::int64_t { return e.xor_mask; },
     [](FaultEvent& e, std::int64_t v) { e.xor_mask = static_cast<std::uint8_t>(v); }},
    {kKeyE2e, "e2e", 0, 1, [](const FaultEvent& e) -> std::int64_t { return e.e2e; },
     [](FaultEvent& e, std::int64_t v) { e.e2e = static_cast<std::uint8_t>(v); }},
}};

inline constexpr std::array<std::string_view, 3> kJointNames = {"base", "azimuth", "elevation"};
inline constexpr std::array<std::string_view, 3> kLineNames = {"a", "b", "index"};

/// Calls f(key, value as TOML text) for every key of the event's kind but time_s and kind, in
/// the order the writer emits them (strings quoted, numbers in their TOML unit).
template <class F>
void for_each_value(const FaultEvent& e, F&& f) {
  const FaultKindSpec& k = spec_of(e.kind);
  auto name = [](const auto& names, auto value) {
    const auto i = static_cast<std::size_t>(value);
    std::string quoted(1, '"');  // built by append: GCC 12's -Wrestrict misfires on "\"" + s
    quoted.append(i < names.size() ? names[i] : std::string_view("?"));
    quoted.push_back('"');
    return quoted;
  };
  if ((k.keys & kKeyJoint) != 0) {
    f("joint", name(kJointNames, e.joint));
  }
  if ((k.keys & kKeyLine) != 0) {
    f("line", name(kLineNames, e.line));
  }
  for (const FaultIntegerKey& key : kFaultIntegers) {
    if ((k.keys & key.bit) != 0) {
      f(key.name, std::to_string(key.get(e)));
    }
  }
  for (const FaultNumberKey& key : kFaultNumbers) {
    if ((k.keys & key.bit) != 0) {
      f(key.name, config::format_double(config::to_toml_unit(e.*key.field, key.unit)));
    }
  }
}

}  // namespace gimbal::sim::detail
