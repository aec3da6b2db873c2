// TOML -> SimConfig: overlay a document on the defaults with the one TOML reader
// (gimbal/config/toml_reader.hpp), refusing unknown keys, wrong types, wrong array lengths and
// out-of-range integers with the full key path and line; then the validator
// (config_validate.cpp) checks ranges and consistency.
#include <string>
#include <utility>
#include <vector>

#include "config_schema.hpp"
#include "fault_schedule_toml.hpp"
#include "gimbal/config/toml_reader.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {

namespace {

/// The reader, with the scenario's one key of its own: a motion preset.
class SimReader : public config::TomlReader {
 public:
  using TomlReader::TomlReader;

  /// The root's unknown keys; the gimbal-fw process's sections are its own reader's and
  /// [faults] is fault_schedule_toml.cpp's.
  void finish() {
    leave(config::kHostSections);
    leave(config::kToolSections);
    constexpr std::array<std::string_view, 1> kFaults = {"faults"};
    leave(kFaults);
    TomlReader::finish();
  }

  void preset(std::string_view key, std::string& name, MotionProfile& motion) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    const auto* s = n->as_string();
    if (s == nullptr) {
      expected(*n, key, "a string");
      return;
    }
    auto profile = motion_preset(s->get());
    if (!profile) {
      error(*n, path_of(key), profile.error());
      return;
    }
    name = s->get();
    motion = std::move(*profile);
  }

  /// A list of sinusoid terms: at most kMaxTerms.
  template <class T, class F>
  void table_array(std::string_view key, std::vector<T>& list, F&& fn) {
    TomlReader::table_array(key, list, kMaxTerms, std::forward<F>(fn));
  }
};

}  // namespace

std::expected<SimConfig, std::string> load_config_string(std::string_view toml_text,
                                                         std::string_view source_name) {
  return load_config_string(toml_text, source_name, default_config());
}

std::expected<SimConfig, std::string> load_config_string(std::string_view toml_text,
                                                         std::string_view source_name,
                                                         const SimConfig& base) {
  auto root = config::parse_document(toml_text, source_name);
  if (!root) {
    return std::unexpected(root.error());
  }
  SimConfig config = base;
  SimReader reader(*root);
  detail::visit_config(reader, config);
  reader.finish();
  detail::read_faults(*root, config.faults, reader.errors());
  if (!reader.ok()) {
    return std::unexpected(reader.report());
  }
  apply_derived(config);
  if (auto ok = validate_config(config); !ok) {
    return std::unexpected(ok.error());
  }
  return config;
}

std::expected<SimConfig, std::string> load_config_file(const std::filesystem::path& path) {
  auto text = config::read_config_text(path);
  if (!text) {
    return std::unexpected(text.error());
  }
  return load_config_string(*text, path.string());
}

std::expected<SimConfig, std::string> load_config_files(std::span<const std::string> paths) {
  SimConfig config = default_config();
  for (const std::string& path : paths) {
    auto text = config::read_config_text(path);
    if (!text) {
      return std::unexpected(text.error());
    }
    auto next = load_config_string(*text, path, config);
    if (!next) {
      return std::unexpected(next.error());
    }
    config = std::move(*next);
  }
  return config;
}

}  // namespace gimbal::sim
