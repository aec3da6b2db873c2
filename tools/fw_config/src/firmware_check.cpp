#include "gimbal/fw_config/firmware_check.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <fmt/format.h>
#include <utility>

#include "gimbal/config/format.hpp"
#include "gimbal/config/range_validator.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"
#include "gimbal/firmware/params/firmware_schema.hpp"
#include "gimbal/platform/linux/tick_waiter.hpp"

namespace gimbal::hostcfg {

namespace {

struct FieldKey {
  std::string_view field;
  const char* key;
};

// fw::validate()'s fields and the keys that set them (the DTG's rate and filter, the joint
// rate filter's cutoff and the fatal lateness follow the inner rate).
constexpr std::array<FieldKey, 11> kFieldKeys = {{
    {"rates.inner_hz", "scenario.inner_rate_hz"},
    {"rates.estimator_hz", "scenario.estimator_rate_hz"},
    {"rates.telemetry_hz", "firmware.telemetry_hz"},
    {"rates.health_hz", "firmware.health_hz"},
    {"dtg.odr", "scenario.inner_rate_hz"},
    {"dtg.filter", "scenario.inner_rate_hz"},
    {"dtg", "board.spi_clock_hz"},
    {"encoders", "board.encoder_lines_per_rev"},
    {"can_rx_budget_per_tick", "firmware.can_rx_budget_per_tick"},
    {"fatal_consecutive_overruns", "firmware.fatal_consecutive_overruns"},
    {"joint_rate_cutoff_hz", "scenario.inner_rate_hz"},
}};

// Set by its own key; bounded by the inner period (two periods at least).
constexpr FieldKey kLateness{"fatal_tick_lateness_ns", "firmware.fatal_tick_lateness_ms"};

bool whole_hz(double hz) { return std::isfinite(hz) && hz == std::round(hz); }

/// Among the keys of one section (field of the section's config, key name), the one whose
/// default makes `ok` true again; `section` when none alone does.
template <class Config, std::size_t N>
std::string blame(const Config& c,
                  const std::array<std::pair<double Config::*, const char*>, N>& keys,
                  const char* section, bool (*ok)(const Config&)) {
  for (const auto& [member, key] : keys) {
    Config probe = c;
    probe.*member = Config{}.*member;
    if (ok(probe)) {
      return fmt::format("{}.{}", section, key);
    }
  }
  return section;
}

bool guidance_ok(const fw::GuidanceConfig& g) {
  fw::Guidance guidance;
  return guidance.configure(g) == fw::GuidanceStatus::kOk;
}

bool health_ok(const fw::HealthConfig& h) { return fw::valid(h); }

}  // namespace

const char* toml_key_of_firmware_field(std::string_view field) {
  for (const FieldKey& fk : kFieldKeys) {
    if (fk.field == field) {
      return fk.key;
    }
  }
  return field == kLateness.field ? kLateness.key : nullptr;
}

std::expected<void, std::string> check_firmware(const HostConfig& c, std::string_view source) {
  const config::GimbalConfig& s = c.gimbal;
  for (const auto& [hz, key] : {std::pair{s.inner_rate_hz, "scenario.inner_rate_hz"},
                                std::pair{s.estimator_rate_hz, "scenario.estimator_rate_hz"}}) {
    if (!whole_hz(hz)) {
      return std::unexpected(fmt::format(
          "{}: {}: gimbal-fw's rates are integers: must be a whole number of Hz (got {})", source,
          key, hz));
    }
  }
  // [firmware]'s ranges, for a config built in code too (a file's were checked as it was read):
  // firmware_config_for_board() copies the keys through the parameter table, which would keep
  // the default for a value out of range.
  config::RangeValidator ranges;
  config::visit_firmware(ranges, c.firmware);
  if (!ranges.errors().empty()) {
    return std::unexpected(fmt::format("{}: {}", source, config::join_problems(ranges.errors())));
  }
  const fw::FirmwareConfig f = firmware_config_for_board(c);
  // The keys fw::validate() also refuses, named here by the key that breaks them.
  if (!guidance_ok(f.guidance)) {
    using G = fw::GuidanceConfig;
    constexpr std::array<std::pair<double G::*, const char*>, 6> kKeys = {{
        {&G::cage_gain_1_s, "cage_gain_1_s"},
        {&G::hold_gain_1_s, "hold_gain_1_s"},
        {&G::slew_max_rate_rad_s, "slew_max_rate_deg_s"},
        {&G::slew_max_accel_rad_s2, "slew_max_accel_deg_s2"},
        {&G::cage_max_rate_rad_s, "cage_max_rate_deg_s"},
        {&G::hold_max_rate_rad_s, "hold_max_rate_deg_s"},
    }};
    return std::unexpected(fmt::format(
        "{}: {}: refused by the guidance (gains times its longest step, 0.1 s, at most 1; "
        "docs/firmware/guidance.md)",
        source, blame(f.guidance, kKeys, "firmware.guidance", guidance_ok)));
  }
  if (!health_ok(f.health)) {
    using H = fw::HealthConfig;
    constexpr std::array<std::pair<double H::*, const char*>, 3> kKeys = {{
        {&H::divergence_nis, "divergence_nis"},
        {&H::max_attitude_sigma_rad, "max_attitude_sigma_deg"},
        {&H::encoder_fatal_uncertainty_rad, "encoder_fatal_uncertainty_deg"},
    }};
    return std::unexpected(fmt::format("{}: {}: refused by the health monitor", source,
                                       blame(f.health, kKeys, "firmware.health", health_ok)));
  }
  if (!std::has_single_bit(f.tune.multisine_period_samples)) {
    return std::unexpected(
        fmt::format("{}: firmware.tune.multisine_period_samples: {} is not a power of two", source,
                    f.tune.multisine_period_samples));
  }
  const platform::linux_os::LinuxTickWaiter waiter;
  if (auto ok = fw::validate(f, waiter.min_period_ns()); !ok) {
    const fw::ConfigProblem& p = ok.error();
    const char* key = toml_key_of_firmware_field(p.field);
    return std::unexpected(
        key != nullptr
            ? fmt::format("{}: {}: {} (the firmware's {})", source, key, p.message, p.field)
            : fmt::format("{}: the firmware's {}: {}", source, p.field, p.message));
  }
  return {};
}

}  // namespace gimbal::hostcfg
