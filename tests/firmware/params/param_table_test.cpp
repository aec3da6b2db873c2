// The parameter table against the config file: every parameter is a key the file has, with the
// file's value in the file's unit, and a set obeys the file's range, type and live marks.
#include "gimbal/firmware/params/param_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/estimator/units.hpp"

namespace gimbal::fw::params {
namespace {

/// A GimbalConfig's sections as the table takes them (the host's FusionSettings has the
/// firmware's FusionConfig's two keys).
struct Sections {
  explicit Sections(config::GimbalConfig c) : config(std::move(c)) {
    fusion.latency_compensation = config.fusion.latency_compensation;
    fusion.history_steps = config.fusion.history_steps;
  }
  GimbalSections view() { return {config.plant, config.estimator, fusion, config.controller}; }
  config::GimbalConfig config;
  FusionConfig fusion;
};

std::uint16_t id_of(std::string_view name) {
  const auto id = find(name);
  EXPECT_TRUE(id.has_value()) << name;
  return id.value_or(0);
}

/// The TOML node a parameter's name points to ("a.b[1].c[2]"), or nullptr when absent.
const toml::node* lookup(const toml::table& root, const std::string& name) {
  const toml::node* node = &root;
  std::size_t pos = 0;
  while (node != nullptr && pos < name.size()) {
    const std::size_t end = name.find_first_of(".[", pos);
    const std::string key = name.substr(pos, end - pos);
    node = node->is_table() ? node->as_table()->get(key) : nullptr;
    pos = end == std::string::npos ? name.size() : end;
    while (node != nullptr && pos < name.size() && name[pos] == '[') {
      const std::size_t close = name.find(']', pos);
      const auto index = std::stoul(name.substr(pos + 1, close - pos - 1));
      node = node->is_array() ? node->as_array()->get(index) : nullptr;
      pos = close + 1;
    }
    if (pos < name.size() && name[pos] == '.') {
      ++pos;
    }
  }
  return node;
}

TEST(ParamTable, EveryParameterIsTheFilesKeyWithTheFilesValue) {
  Sections s(config::default_gimbal_config());
  s.config.controller.notch_count_a = 1;  // one slot of each array written, the rest absent
  s.config.controller.notch_a[0] = {.center_hz = 55.0, .bandwidth_hz = 11.0, .depth_db = 20.0};
  const std::string text = config::gimbal_to_toml(s.config);
  const toml::table root = toml::parse(text);
  const std::uint16_t n = param_count();
  ASSERT_GT(n, 60U);
  std::size_t compared = 0;
  std::set<std::string> names;
  for (std::uint16_t id = 0; id < n; ++id) {
    const auto info = describe(s.view(), id);
    ASSERT_TRUE(info.has_value()) << id;
    const std::string name(info->name_view());
    EXPECT_TRUE(names.insert(name).second) << "two parameters named " << name;
    EXPECT_EQ(find(name).value_or(0xFFFF), id) << name;
    const double value = get(s.view(), id).value();
    const toml::node* node = lookup(root, name);
    if (name.ends_with(".count")) {
      const toml::node* arr = lookup(root, name.substr(0, name.size() - 6));
      const std::size_t in_file = arr != nullptr && arr->is_array() ? arr->as_array()->size() : 0;
      EXPECT_EQ(value, static_cast<double>(in_file)) << name;
      ++compared;
      continue;
    }
    if (node == nullptr) {
      // Only the unused slots of a notch array are not in the file.
      EXPECT_NE(name.find("notch_"), std::string::npos) << name << " is not in the file";
      continue;
    }
    double in_file = 0.0;
    if (info->type == ParamType::kBool) {
      ASSERT_TRUE(node->is_boolean()) << name;
      in_file = node->as_boolean()->get() ? 1.0 : 0.0;
    } else {
      ASSERT_TRUE(node->is_number()) << name;
      in_file = node->value<double>().value();
    }
    if (value != in_file) {  // equal infinities pass here
      EXPECT_NEAR(value, in_file, 1e-12 * std::max(1.0, std::abs(in_file))) << name;
    }
    ++compared;
  }
  EXPECT_GT(compared, 60U);
  std::printf("%u parameters, %zu compared with the file (schema hash %08x)\n",
              static_cast<unsigned>(n), compared, static_cast<unsigned>(schema_hash()));
  EXPECT_TRUE(names.contains("controller.wn_hz"));
  EXPECT_TRUE(names.contains("estimator.arw_deg_sqrt_h[1]"));
  EXPECT_TRUE(names.contains("plant.J_Ga_a_kg_m2[0][2]"));
  EXPECT_TRUE(names.contains("controller.notch_elevation[1].depth_db"));
}

TEST(ParamTable, ValuesAreInTheFilesUnit) {
  Sections s(config::default_gimbal_config());
  s.config.estimator.arw_rad_sqrt_s.y() = 0.02 * est::units::kDegPerSqrtHour;
  s.config.controller.max_elevation_rad = 60.0 * est::units::kDeg;
  EXPECT_NEAR(get(s.view(), id_of("estimator.arw_deg_sqrt_h[1]")).value(), 0.02, 1e-15);
  EXPECT_NEAR(get(s.view(), id_of("controller.max_elevation_deg")).value(), 60.0, 1e-12);
  ASSERT_TRUE(set(s.view(), id_of("estimator.bias_prior_deg_h[2]"), 300.0).has_value());
  EXPECT_NEAR(s.config.estimator.bias_prior_rad_s.z(), 300.0 * est::units::kDegPerHour, 1e-18);
}

TEST(ParamTable, SetObeysTheFilesRangeAndTypeAndWritesNothingOnARefusal) {
  Sections s(config::default_gimbal_config());
  const config::GimbalConfig before = s.config;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* name;
    double value;
    ParamError error;
  };
  for (const Case& c :
       {Case{"controller.xi", 0.0, ParamError::kOutOfRange},
        Case{"controller.xi", nan, ParamError::kOutOfRange},
        Case{"controller.wn_hz", inf, ParamError::kOutOfRange},
        Case{"controller.max_elevation_deg", 90.0, ParamError::kOutOfRange},
        Case{"plant.m_a_kg", 1e9, ParamError::kOutOfRange},
        Case{"controller.anti_windup", 0.5, ParamError::kWrongType},
        Case{"controller.anti_windup", 2.0, ParamError::kOutOfRange},
        Case{"fusion.history_steps", 65.0, ParamError::kOutOfRange},
        Case{"fusion.history_steps", 0.0, ParamError::kOutOfRange},
        Case{"fusion.history_steps", 2.5, ParamError::kWrongType},
        Case{"fusion.history_steps", inf, ParamError::kOutOfRange},
        Case{"controller.notch_azimuth.count", static_cast<double>(ctl::kMaxNotchesPerAxis + 1),
             ParamError::kOutOfRange}}) {
    const auto r = set(s.view(), id_of(c.name), c.value);
    ASSERT_FALSE(r.has_value()) << c.name << " = " << c.value;
    EXPECT_EQ(r.error(), c.error) << c.name << " = " << c.value;
  }
  EXPECT_EQ(s.config.controller, before.controller);
  EXPECT_EQ(s.config.fusion, before.fusion);
  EXPECT_EQ(s.config.plant.m_a_kg, before.plant.m_a_kg);

  EXPECT_EQ(set(s.view(), param_count(), 1.0).error(), ParamError::kUnknownId);
  EXPECT_EQ(get(s.view(), param_count()).error(), ParamError::kUnknownId);
  EXPECT_EQ(find("controller.nope").error(), ParamError::kUnknownId);

  ASSERT_TRUE(set(s.view(), id_of("controller.max_elevation_deg"), 89.9).has_value());
  ASSERT_TRUE(set(s.view(), id_of("fusion.history_steps"), 64.0).has_value());
  ASSERT_TRUE(set(s.view(), id_of("controller.anti_windup"), 0.0).has_value());
  ASSERT_TRUE(set(s.view(), id_of("estimator.bias_state_tau_s[0]"), inf).has_value());
  EXPECT_EQ(s.fusion.history_steps, 64U);
  EXPECT_FALSE(s.config.controller.anti_windup);
  EXPECT_TRUE(std::isinf(s.config.estimator.bias_state_tau_s.x()));
}

TEST(ParamTable, LiveMarksAreTheSchemas) {
  Sections s(config::default_gimbal_config());
  auto live = [&](const char* name) { return describe(s.view(), id_of(name)).value().live; };
  EXPECT_TRUE(live("controller.wn_hz"));
  EXPECT_TRUE(live("controller.wn_elevation_hz"));
  EXPECT_TRUE(live("controller.xi"));
  EXPECT_TRUE(live("controller.tau_max_e_N_m"));
  EXPECT_TRUE(live("estimator.ins_euler_sigma_deg[2]"));
  EXPECT_TRUE(live("estimator.innovation_gate_nis"));
  EXPECT_FALSE(live("controller.max_elevation_deg"));
  EXPECT_FALSE(live("controller.notch_azimuth[0].center_hz"));
  EXPECT_FALSE(live("plant.m_a_kg"));
  EXPECT_FALSE(live("estimator.bias_prior_deg_h[0]"));
  EXPECT_FALSE(live("fusion.history_steps"));
}

TEST(ParamTable, TheSchemaHashIsTheNamesAndTypesInIdOrder) {
  // FNV-1a over each name's bytes then its type, recomputed here from describe().
  Sections s(config::default_gimbal_config());
  std::uint32_t h = 2166136261U;
  for (std::uint16_t id = 0; id < param_count(); ++id) {
    const ParamInfo info = describe(s.view(), id).value();
    for (const char ch : info.name_view()) {
      h = (h ^ static_cast<unsigned char>(ch)) * 16777619U;
    }
    h = (h ^ static_cast<std::uint8_t>(info.type)) * 16777619U;
  }
  EXPECT_EQ(schema_hash(), h);
}

}  // namespace
}  // namespace gimbal::fw::params
