#pragma once
// gimbal-param's dump and load (docs/tools/gimbal-param.md): a TOML file with one [params]
// table of the firmware's names and values, in the file's units, and the schema it came from.
//
//   # gimbal-param dump: 98 parameters, schema 4777b5b8
//   schema = "4777b5b8"
//   [params]
//   "controller.wn_hz" = 40.0
//
// Values are written so that they read back to the same double (shortest round trip; inf and
// nan as TOML has them); a load checks every key and value before anything is sent.
#include <cstdint>
#include <expected>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gimbal::tools::param {

struct ParamValue {
  std::string name;
  std::uint8_t type = 0;  ///< 0 real, 1 bool, 2 integer
  double value = 0.0;
};

struct ParamFile {
  std::uint32_t schema_hash = 0;
  bool has_schema = false;
  std::vector<ParamValue> values;  ///< by name (a TOML table has no order)
};

[[nodiscard]] std::string dump_params(std::uint32_t schema_hash,
                                      const std::vector<ParamValue>& values);
/// One value as TOML writes it (for get's output too).
[[nodiscard]] std::string format_value(std::uint8_t type, double value);
/// The file's [params] (types are not known here: 0). A problem names the key and its line.
[[nodiscard]] std::expected<ParamFile, std::string> parse_params(std::string_view text,
                                                                 std::string_view source);

}  // namespace gimbal::tools::param
