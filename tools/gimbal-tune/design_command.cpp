#include "design_command.hpp"

#include <cmath>
#include <fmt/format.h>

#include "identify_json.hpp"

namespace gimbal::tunecli {

namespace {

std::string describe_axis(const tune::AxisDesign& a) {
  std::string notches;
  for (const ctl::NotchConfig& n : a.notches) {
    notches +=
        fmt::format(" {:.2f} Hz / {:.1f} Hz / {:.1f} dB;", n.center_hz, n.bandwidth_hz, n.depth_db);
  }
  const tune::LoopResponse& l = a.loop;
  return fmt::format(
      "  {}: inertia {:.5g} kg m^2, PI wn {:.2f} Hz for a natural frequency of {:.2f} Hz, "
      "notches:{}\n"
      "    designed loop: gain margin {:.1f} dB, phase margin {:.1f} deg at {:.1f} Hz, "
      "natural frequency {:.1f} Hz, bandwidth {:.1f} Hz\n",
      tune::to_string(a.axis), a.inertia_kg_m2, a.wn_hz, a.natural_frequency_hz,
      notches.empty() ? " none" : notches, l.worst_gain_margin_db, l.worst_phase_margin_deg,
      l.margins.gain_crossover_hz, l.natural_frequency_hz, l.margins.closed_loop_bandwidth_hz);
}

nlohmann::json axis_json(const tune::AxisDesign& a) {
  nlohmann::json notches = nlohmann::json::array();
  for (const ctl::NotchConfig& n : a.notches) {
    notches.push_back(
        {{"center_hz", n.center_hz}, {"bandwidth_hz", n.bandwidth_hz}, {"depth_db", n.depth_db}});
  }
  nlohmann::json res = nlohmann::json::array();
  for (const tune::ResonanceNotch& r : a.resonances) {
    res.push_back({{"frequency_hz", r.resonance.frequency_hz},
                   {"damping", r.resonance.damping},
                   {"decision", tune::to_string(r.decision)},
                   {"loop_gain_db", finite_or_null(r.loop_gain_db)}});
  }
  const tune::LoopResponse& l = a.loop;
  return {{"axis", tune::to_string(a.axis)},
          {"inertia_kg_m2", a.inertia_kg_m2},
          {"own_wn_hz", a.own_wn_hz},
          {"wn_hz", a.wn_hz},
          {"target_natural_frequency_hz", a.natural_frequency_hz},
          {"notches", notches},
          {"resonances", res},
          {"margins", margins_json(l.margins)},
          {"worst_gain_margin_db", finite_or_null(l.worst_gain_margin_db)},
          {"worst_phase_margin_deg", finite_or_null(l.worst_phase_margin_deg)},
          {"natural_frequency_hz", l.natural_frequency_hz},
          {"requested_worst_gain_margin_db", finite_or_null(a.requested_loop.worst_gain_margin_db)},
          {"requested_worst_phase_margin_deg",
           finite_or_null(a.requested_loop.worst_phase_margin_deg)}};
}

}  // namespace

tune::DesignOptions with_allowances(tune::DesignOptions requirement) {
  requirement.min_gain_margin_db += kGainMarginAllowanceDb;
  requirement.min_phase_margin_deg += kPhaseMarginAllowanceDeg;
  return requirement;
}

std::string describe(const tune::LoopDesign& d) {
  std::string s = fmt::format(
      "design: natural frequency {:.2f} Hz{} (PI wn {:.2f} Hz; the slower axis's), xi {:.3g} at "
      "{:.0f} Hz\n",
      d.natural_frequency_hz, d.lowered ? "" : " (the target)", d.wn_hz, d.xi, d.sample_rate_hz);
  if (d.lowered) {
    s += "  " + d.lowered_reason + "\n";
  }
  for (const auto* a : {&d.azimuth, &d.elevation}) {
    if (*a) {
      s += describe_axis(**a);
    }
  }
  return s;
}

nlohmann::json to_json(const tune::LoopDesign& d) {
  nlohmann::json j = {{"sample_rate_hz", d.sample_rate_hz},
                      {"requested_wn_hz", d.requested_wn_hz},
                      {"natural_frequency_hz", d.natural_frequency_hz},
                      {"wn_hz", d.wn_hz},
                      {"xi", d.xi},
                      {"lowered", d.lowered},
                      {"lowered_reason", d.lowered_reason},
                      {"kp_discrete_1_s", d.kp_discrete_1_s},
                      {"ki_discrete_1_s2", d.ki_discrete_1_s2},
                      {"axes", nlohmann::json::array()}};
  for (const auto* a : {&d.azimuth, &d.elevation}) {
    if (*a) {
      j["axes"].push_back(axis_json(**a));
    }
  }
  return j;
}

}  // namespace gimbal::tunecli
