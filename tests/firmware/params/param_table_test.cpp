// The parameter table against the config file: every parameter is a key the file has (the
// gimbal's sections and gimbal-fw's [firmware]), with the file's value in the file's unit, and
// a set obeys the file's range, type and live or restart marks.
#include "gimbal/firmware/params/param_table.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/firmware/params/firmware_schema.hpp"
#include "gimbal/fw_config/host_config.hpp"

namespace gimbal::fw::params {
namespace {

/// The firmware config the board builds from a host config (firmware_config_for_board()).
FirmwareConfig board_config(const hostcfg::HostConfig& host = hostcfg::default_host_config()) {
  return hostcfg::firmware_config_for_board(host);
}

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
  hostcfg::HostConfig host = hostcfg::default_host_config();
  host.gimbal.controller.notch_count_a = 1;  // one slot of each array written, the rest absent
  host.gimbal.controller.notch_a[0] = {.center_hz = 55.0, .bandwidth_hz = 11.0, .depth_db = 20.0};
  host.firmware.overrun_policy = OverrunPolicy::kCatchUp;
  host.firmware.health.ins_timeout_ns = 123'456'789;
  const FirmwareConfig s = board_config(host);
  const std::string text =
      config::gimbal_to_toml(host.gimbal) + hostcfg::host_sections_to_toml(host);
  const toml::table root = toml::parse(text);
  const std::uint16_t n = param_count();
  ASSERT_GT(n, 60U);
  std::size_t compared = 0;
  std::size_t firmware_keys = 0;
  std::set<std::string> names;
  for (std::uint16_t id = 0; id < n; ++id) {
    const auto info = describe(s, id);
    ASSERT_TRUE(info.has_value()) << id;
    const std::string name(info->name_view());
    EXPECT_TRUE(names.insert(name).second) << "two parameters named " << name;
    EXPECT_EQ(find(name).value_or(0xFFFF), id) << name;
    const double value = get(s, id).value();
    const toml::node* node = lookup(root, name);
    firmware_keys += name.starts_with("firmware.") ? 1U : 0U;
    if (name.ends_with(".count")) {
      const toml::node* arr = lookup(root, name.substr(0, name.size() - 6));
      const std::size_t in_file = arr != nullptr && arr->is_array() ? arr->as_array()->size() : 0;
      EXPECT_EQ(value, static_cast<double>(in_file)) << name;
      ++compared;
      continue;
    }
    if (node != nullptr && node->is_string()) {  // an enumerated key: the choice's index
      const auto index = static_cast<std::size_t>(value);
      std::string_view choice;
      if (name == "firmware.overrun_policy") {
        ASSERT_LT(index, config::kOverrunPolicies.size());
        choice = config::kOverrunPolicies[index].name;
      } else {
        ASSERT_EQ(name, "estimator.ins_error_model");
        ASSERT_LT(index, config::kInsErrorModels.size());
        choice = config::kInsErrorModels[index].name;
      }
      EXPECT_EQ(choice, node->as_string()->get()) << name;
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
  EXPECT_GE(firmware_keys, 30U);  // [firmware] and its five sub-tables
  std::printf("%u parameters, %zu compared with the file (schema hash %08x)\n",
              static_cast<unsigned>(n), compared, static_cast<unsigned>(schema_hash()));
  EXPECT_TRUE(names.contains("controller.wn_hz"));
  EXPECT_TRUE(names.contains("estimator.arw_deg_sqrt_h[1]"));
  EXPECT_TRUE(names.contains("plant.J_Ga_a_kg_m2[0][2]"));
  EXPECT_TRUE(names.contains("controller.notch_elevation[1].depth_db"));
  EXPECT_TRUE(names.contains("firmware.health.ins_timeout_ms"));
  EXPECT_TRUE(names.contains("firmware.temperature.observe_period_s"));
}

TEST(ParamTable, ValuesAreInTheFilesUnit) {
  FirmwareConfig s = board_config();
  s.estimator.arw_rad_sqrt_s.y() = 0.02 * est::units::kDegPerSqrtHour;
  s.controller.max_elevation_rad = 60.0 * est::units::kDeg;
  EXPECT_NEAR(get(s, id_of("estimator.arw_deg_sqrt_h[1]")).value(), 0.02, 1e-15);
  EXPECT_NEAR(get(s, id_of("controller.max_elevation_deg")).value(), 60.0, 1e-12);
  ASSERT_TRUE(set(s, id_of("estimator.bias_prior_deg_h[2]"), 300.0).has_value());
  EXPECT_NEAR(s.estimator.bias_prior_rad_s.z(), 300.0 * est::units::kDegPerHour, 1e-18);
}

TEST(ParamTable, SetObeysTheFilesRangeAndTypeAndWritesNothingOnARefusal) {
  FirmwareConfig s = board_config();
  const FirmwareConfig before = s;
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
    const auto r = set(s, id_of(c.name), c.value);
    ASSERT_FALSE(r.has_value()) << c.name << " = " << c.value;
    EXPECT_EQ(r.error(), c.error) << c.name << " = " << c.value;
  }
  EXPECT_EQ(s.controller, before.controller);
  EXPECT_EQ(s.fusion, before.fusion);
  EXPECT_EQ(s.model.m_a_kg, before.model.m_a_kg);

  EXPECT_EQ(set(s, param_count(), 1.0).error(), ParamError::kUnknownId);
  EXPECT_EQ(get(s, param_count()).error(), ParamError::kUnknownId);
  EXPECT_EQ(find("controller.nope").error(), ParamError::kUnknownId);

  ASSERT_TRUE(set(s, id_of("controller.max_elevation_deg"), 89.9).has_value());
  ASSERT_TRUE(set(s, id_of("fusion.history_steps"), 64.0).has_value());
  ASSERT_TRUE(set(s, id_of("controller.anti_windup"), 0.0).has_value());
  ASSERT_TRUE(set(s, id_of("estimator.bias_state_tau_s[0]"), inf).has_value());
  EXPECT_EQ(s.fusion.history_steps, 64U);
  EXPECT_FALSE(s.controller.anti_windup);
  EXPECT_TRUE(std::isinf(s.estimator.bias_state_tau_s.x()));
}

TEST(ParamTable, LiveMarksAreTheSchemas) {
  FirmwareConfig s = board_config();
  auto live = [&](const char* name) { return describe(s, id_of(name)).value().live; };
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

TEST(ParamTable, FirmwareKeysAreLiveRestartOrIdleAsTheSchemaSays) {
  const FirmwareConfig s = board_config();
  auto mark = [&](const char* name) {
    const ParamInfo info = describe(s, id_of(name)).value();
    EXPECT_FALSE(info.live && info.restart) << name;
    return info.live ? "live" : (info.restart ? "restart" : "idle");
  };
  for (const auto& [name, want] : std::initializer_list<std::pair<const char*, const char*>>{
           {"firmware.can_rx_budget_per_tick", "live"},
           {"firmware.publish_estimator_inputs", "live"},
           {"firmware.warm_start.save_period_s", "live"},
           {"firmware.temperature.observe_period_s", "live"},
           {"firmware.telemetry_hz", "restart"},
           {"firmware.overrun_policy", "restart"},
           {"firmware.fatal_tick_lateness_ms", "restart"},
           {"firmware.ins_max_age_ms", "restart"},
           {"firmware.health.divergence_nis", "restart"},
           {"firmware.guidance.hold_gain_1_s", "restart"},
           {"firmware.temperature.compensate", "restart"},
           {"firmware.tune.max_torque_N_m", "idle"},
       }) {
    EXPECT_STREQ(mark(name), want) << name;
  }
  std::array<bool, kMaxParams> any_mode{};
  any_mode_marks(any_mode);
  for (std::uint16_t id = 0; id < param_count(); ++id) {
    const ParamInfo info = describe(s, id).value();
    EXPECT_EQ(any_mode[id], info.live || info.restart) << info.name_view();
  }
}

TEST(ParamTable, CountsInNanosecondsAndChoicesAreSetInTheFilesTerms) {
  FirmwareConfig s = board_config();
  // A count the file gives in ms: get in ms, set rounds to the nanosecond.
  EXPECT_EQ(get(s, id_of("firmware.health.ins_timeout_ms")).value(), 100.0);
  ASSERT_TRUE(set(s, id_of("firmware.health.ins_timeout_ms"), 12.3456789).has_value());
  EXPECT_EQ(s.health.ins_timeout_ns, 12'345'679U);
  ASSERT_TRUE(set(s, id_of("firmware.ins_max_age_ms"), 20.0).has_value());
  EXPECT_EQ(s.can_rx.max_age_us, 20'000U);
  EXPECT_EQ(set(s, id_of("firmware.health.ins_timeout_ms"), 1e30).error(), ParamError::kOutOfRange);
  // Not 0 (the keys' "off") but rounding to 0 ns: refused.
  EXPECT_EQ(set(s, id_of("firmware.fatal_tick_lateness_ms"), 1e-7).error(),
            ParamError::kOutOfRange);
  EXPECT_EQ(s.fatal_tick_lateness_ns, 100'000'000U);
  EXPECT_EQ(s.health.ins_timeout_ns, 12'345'679U);
  // An enumerated key: its choice's index.
  const std::uint16_t policy = id_of("firmware.overrun_policy");
  EXPECT_EQ(describe(s, policy).value().type, ParamType::kInteger);
  EXPECT_EQ(get(s, policy).value(), 0.0);
  ASSERT_TRUE(set(s, policy, 1.0).has_value());
  EXPECT_EQ(s.overrun_policy, OverrunPolicy::kCatchUp);
  EXPECT_EQ(set(s, policy, 2.0).error(), ParamError::kOutOfRange);
  EXPECT_EQ(set(s, policy, 0.5).error(), ParamError::kWrongType);
  EXPECT_EQ(s.overrun_policy, OverrunPolicy::kCatchUp);
  // A set of another key leaves the choice alone.
  ASSERT_TRUE(set(s, id_of("firmware.telemetry_hz"), 25.0).has_value());
  EXPECT_EQ(s.rates.telemetry_hz, 25U);
  EXPECT_EQ(s.overrun_policy, OverrunPolicy::kCatchUp);
}

TEST(ParamTable, TheSchemaHashIsTheNamesAndTypesInIdOrder) {
  // FNV-1a over each name's bytes then its type, recomputed here from describe().
  FirmwareConfig s = board_config();
  std::uint32_t h = 2166136261U;
  for (std::uint16_t id = 0; id < param_count(); ++id) {
    const ParamInfo info = describe(s, id).value();
    for (const char ch : info.name_view()) {
      h = (h ^ static_cast<unsigned char>(ch)) * 16777619U;
    }
    h = (h ^ static_cast<std::uint8_t>(info.type)) * 16777619U;
  }
  EXPECT_EQ(schema_hash(), h);
}

}  // namespace
}  // namespace gimbal::fw::params
