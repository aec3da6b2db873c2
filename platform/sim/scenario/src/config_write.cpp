// SimConfig -> TOML: every key of config_schema.hpp, in its TOML unit, with the shortest
// decimal that reads back to the same struct value.
#include <string>

#include "config_schema.hpp"
#include "fault_schedule_toml.hpp"
#include "gimbal/config/toml_writer.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {

namespace {

/// The writer, with the scenario's one key of its own: a motion preset (its name).
class Writer : public config::TomlWriter {
 public:
  void preset(std::string_view key, const std::string& name, const MotionProfile& /*motion*/) {
    put(key, config::toml_string(name));
  }
};

}  // namespace

std::string to_toml(const SimConfig& config) {
  Writer w;
  detail::visit_config(w, config);
  return "# gimbal-sim configuration: every key, as the run used it (docs/config.md).\n"
         "# Units are in the key names. [scenario.motion] preset is the base profile the\n"
         "# tables below it override.\n" +
         w.text() + detail::write_faults(config.faults);
}

}  // namespace gimbal::sim
