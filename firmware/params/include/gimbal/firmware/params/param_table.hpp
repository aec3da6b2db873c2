// The firmware's parameters: every key of the gimbal schema's sections (gimbal_schema.hpp:
// [plant], the firmware's model of the gimbal; [estimator]; [fusion]; [controller]) and of
// [firmware] (firmware_schema.hpp), one per number, so a vector is three and a matrix nine
// ("estimator.arw_deg_sqrt_h[1]", "plant.J_Ga_a_kg_m2[0][2]", "firmware.health.divergence_nis").
// Numbered in the walk's order from 0: the schemas are the only list, and this is one more
// visitor of them, so a key the config file has is a parameter with the file's unit, range and
// live or restart mark (docs/firmware/parameters.md). No table is stored: each call walks the
// schemas over the FirmwareConfig it is given (about 140 keys, a few microseconds).
// Values cross this interface in the TOML unit (deg/h, deg, Hz, ms), as the file has them; an
// enumerated key is its choice's index (firmware.overrun_policy: 0 skip, 1 catch_up).
// Portable: no heap, no strings.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/firmware/params/config_range.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw::params {

/// A name's longest, with its terminating NUL.
inline constexpr std::size_t kNameCapacity = 48;

enum class ParamType : std::uint8_t {
  kReal = 0,
  kBool = 1,     ///< 0 or 1
  kInteger = 2,  ///< a whole number in [min, max] (an enumerated key: its choice's index)
};

/// Why a parameter operation was refused (GMB_ParamRsp's status; 0 is success).
enum class ParamError : std::uint8_t {
  kUnknownId = 1,    ///< no parameter has that id (or that name)
  kWrongType = 2,    ///< a bool not 0 or 1, an integer not whole
  kOutOfRange = 3,   ///< outside the key's range (the config file's rule), or not finite
  kUnsafeMode = 4,   ///< neither live nor restart, and the firmware is not in CAGE or SAFE
  kRefused = 5,      ///< in range, but the whole config it makes is refused (validate())
  kBadRequest = 6,   ///< a malformed request: unknown operation, bad CRC or counter
  kStoreFailed = 7,  ///< save or load: the store refused
};

struct ParamInfo {
  std::uint16_t id = 0;
  std::array<char, kNameCapacity> name{};  ///< NUL-terminated
  ParamType type = ParamType::kReal;
  double unit = 1.0;  ///< value in the TOML unit * unit = the firmware's (SI) value
  /// The range in the TOML unit: every value the key takes (for a bool [0, 1]); open ends,
  /// infinities and the sane limits as the config file's rule has them.
  config::Range range{};
  /// live: set in any mode, in effect from the next task boundary. restart: set in any mode,
  /// in effect from the next start (save it first). Neither: set only in CAGE or SAFE, in
  /// effect from the next task boundary.
  bool live = false;
  bool restart = false;
  [[nodiscard]] std::string_view name_view() const { return std::string_view(name.data()); }
};

/// At least param_count(): the size of the arrays read_all() and any_mode_marks() fill.
inline constexpr std::size_t kMaxParams = 160;

/// How many parameters there are (the same for every config).
[[nodiscard]] std::uint16_t param_count();

/// A 32-bit FNV-1a hash of every name and type in id order: a saved set whose hash differs
/// was written by another schema (the store migrates it by name).
[[nodiscard]] std::uint32_t schema_hash();

[[nodiscard]] Result<ParamInfo, ParamError> describe(const FirmwareConfig& s, std::uint16_t id);

/// The value in the TOML unit (a bool 0 or 1).
[[nodiscard]] Result<double, ParamError> get(const FirmwareConfig& s, std::uint16_t id);

/// Every value in id order (TOML unit), in one walk; values.size() >= param_count().
void read_all(const FirmwareConfig& s, std::span<double> values);

/// In id order, in one walk, whether each parameter may be set in any mode (live or restart);
/// marks.size() >= param_count().
void any_mode_marks(std::span<bool> marks);

/// Writes value (TOML unit) after checking its type and the key's range; nothing else (the
/// cross-key rules are the caller's: fw::validate()). On an error nothing is written.
[[nodiscard]] Result<void, ParamError> set(FirmwareConfig& s, std::uint16_t id, double value);

/// The id of a name ("controller.wn_hz").
[[nodiscard]] Result<std::uint16_t, ParamError> find(std::string_view name);

}  // namespace gimbal::fw::params
