// The parameter service's rules (issue 16; docs/firmware/parameters.md), over the parameter
// table (firmware/params): what a list, describe, get, set or revert may do to the running
// firmware's config, and when a set takes effect. The CAN requests (GMB_ParamReq) call it;
// the firmware applies what it staged at a task boundary (Firmware::inner_task, before the
// loop runs), so a tick never runs half a change.
//
// - A set is checked by the config file's rules: the key's type and range (the schema's), then
//   the whole config it makes (the cross-key rules, gimbal_rules.hpp, and fw::validate()).
// - A key the schema marks live or restart may change in any mode; any other only in CAGE or
//   SAFE (and the mode is checked again when the change is applied). A restart key's new value
//   is the config's (get and a save show it) but the parts keep the one they started with
//   (firmware_schema.hpp). A set to the value it has, staged and running, is no change,
//   accepted in any mode (a whole dump loaded back).
// - Sets are staged until one with commit: the staged ones are then applied together, so a
//   group (an axis's wn and xi, say) never runs half-changed.
// - Defaults: the config the firmware started with; revert stages them all (a commit).
// Portable: four FirmwareConfig copies, no heap.
#pragma once

#include <array>
#include <cstdint>

#include "gimbal/drivers/can/command_messages.hpp"
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/firmware/params/param_table.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw {

struct ParamServiceCounters {
  std::uint64_t sets_accepted = 0;
  std::uint64_t refused_unknown_id = 0;
  std::uint64_t refused_wrong_type = 0;
  std::uint64_t refused_out_of_range = 0;
  std::uint64_t refused_unsafe_mode = 0;
  std::uint64_t refused_by_rules = 0;
  std::uint64_t applied = 0;           ///< committed sets applied at a task boundary
  std::uint64_t dropped_at_apply = 0;  ///< committed, but the mode no longer allowed them
};

/// A committed set, taken at a task boundary.
struct ParamChange {
  const FirmwareConfig* config = nullptr;  ///< nullptr: nothing to apply
  /// Every key that differs from the running config is live or restart.
  bool only_any_mode = true;
};

class ParamService {
 public:
  /// defaults: what revert returns to and what a save is the difference from (the config
  /// start() was given); running: what the firmware runs (the saved set over it).
  /// min_period_ns: the platform's (fw::validate()).
  void start(const FirmwareConfig& defaults, const FirmwareConfig& running,
             std::uint64_t min_period_ns);
  [[nodiscard]] const FirmwareConfig& defaults() const { return defaults_; }

  [[nodiscard]] static std::uint16_t count() { return params::param_count(); }
  [[nodiscard]] gimbal::Result<params::ParamInfo, params::ParamError> describe(
      std::uint16_t id) const;
  /// The staged value (the running one once applied), in the key's TOML unit.
  [[nodiscard]] gimbal::Result<double, params::ParamError> get(std::uint16_t id) const;
  [[nodiscard]] gimbal::Result<double, params::ParamError> default_value(std::uint16_t id) const;

  /// Stages value for id; with commit, everything staged is applied at the next boundary.
  [[nodiscard]] gimbal::Result<void, params::ParamError> set(std::uint16_t id, double value,
                                                             drivers::can::Mode mode, bool commit);
  /// What is staged is applied at the next boundary (a group set without commit, then this).
  void commit() { committed_ = true; }
  /// Stages every default (a commit).
  [[nodiscard]] gimbal::Result<void, params::ParamError> revert(drivers::can::Mode mode);

  /// At a task boundary: the committed change against running (the firmware's config now),
  /// if any. A change with a key neither live nor restart while mode is not CAGE or SAFE is
  /// dropped (counted), and the staged values return to the running ones.
  [[nodiscard]] ParamChange take(const FirmwareConfig& running, drivers::can::Mode mode);

  [[nodiscard]] const ParamServiceCounters& counters() const { return counters_; }
  [[nodiscard]] bool pending() const { return committed_; }

  /// The cross-key rules and fw::validate() on a whole config: the first key they name, or
  /// nullptr (what a set's last check runs).
  [[nodiscard]] static const char* rules_problem(const FirmwareConfig& c,
                                                 std::uint64_t min_period_ns);

 private:
  /// Every key that differs between a and b is live or restart (two walks).
  [[nodiscard]] bool only_any_mode_differ(const FirmwareConfig& a, const FirmwareConfig& b);
  void count_refusal(params::ParamError e);

  FirmwareConfig defaults_{};
  FirmwareConfig staged_{};
  FirmwareConfig running_{};  ///< what the firmware runs (the last change taken)
  FirmwareConfig candidate_{};
  std::uint64_t min_period_ns_ = 1;
  bool committed_ = false;
  ParamServiceCounters counters_{};
  std::array<bool, params::kMaxParams> any_mode_{};
  std::array<double, params::kMaxParams> values_a_{};
  std::array<double, params::kMaxParams> values_b_{};
};

/// A parameter may change in mode: any_mode (live or restart), or the mode is CAGE or SAFE.
[[nodiscard]] bool param_change_allowed(bool any_mode, drivers::can::Mode mode);

}  // namespace gimbal::fw
