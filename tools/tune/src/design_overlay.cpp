// apply_design and overlay_toml (design.hpp): the design as config keys, validated by the
// config's own validator, and written as a TOML overlay.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>

#include "gimbal/config/format.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/tune/design.hpp"

namespace gimbal::tune {

namespace {

constexpr double kDesignInertiaTolerance = 1e-12;  // relative: M0(i, i) against the fit

void design_set_notches(const std::vector<ctl::NotchConfig>& notches,
                        std::array<ctl::NotchConfig, ctl::kMaxNotchesPerAxis>& out,
                        std::uint8_t& count) {
  out = {};
  std::copy(notches.begin(), notches.end(), out.begin());  // at most out.size(): checked
  count = static_cast<std::uint8_t>(notches.size());
}

std::string design_matrix_toml(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (Eigen::Index r = 0; r < 3; ++r) {
    s += r == 0 ? "[" : ", [";
    for (Eigen::Index c = 0; c < 3; ++c) {
      s += (c == 0 ? "" : ", ") + config::format_double(m(r, c));
    }
    s += "]";
  }
  return s + "]";
}

std::string design_notches_toml(const std::array<ctl::NotchConfig, ctl::kMaxNotchesPerAxis>& n,
                                std::size_t count) {
  std::string s = "[";
  for (std::size_t i = 0; i < count; ++i) {
    s +=
        fmt::format("{}{{ center_hz = {}, bandwidth_hz = {}, depth_db = {} }}", i == 0 ? "" : ", ",
                    config::format_double(n[i].center_hz), config::format_double(n[i].bandwidth_hz),
                    config::format_double(n[i].depth_db));
  }
  return s + "]";
}

std::string design_axis_comment(const AxisDesign& a) {
  std::string notches;
  for (const ctl::NotchConfig& n : a.notches) {
    notches += fmt::format(", notch {:.6g} Hz / {:.4g} Hz / {:.3g} dB", n.center_hz, n.bandwidth_hz,
                           n.depth_db);
  }
  return fmt::format(
      "# {}: J_model {:.6g} kg m^2 (the fit's), gain margin {:.3g} dB, phase margin {:.3g} deg, "
      "closed-loop natural frequency {:.4g} Hz (PI wn {:.6g} Hz), own wn {:.6g} Hz{}\n",
      to_string(a.axis), a.inertia_kg_m2, a.loop.worst_gain_margin_db,
      a.loop.worst_phase_margin_deg, a.loop.natural_frequency_hz, a.wn_hz, a.own_wn_hz,
      notches.empty() ? std::string(", no notch") : notches);
}

}  // namespace

std::expected<config::GimbalConfig, std::string> apply_design(const LoopDesign& d,
                                                              const config::GimbalConfig& base) {
  if (!d.azimuth && !d.elevation) {
    return std::unexpected(std::string("the design has no axis"));
  }
  if (base.inner_rate_hz != d.sample_rate_hz) {
    return std::unexpected(fmt::format(
        "scenario.inner_rate_hz: the base config's inner rate is {} Hz but the design is for the "
        "loop at {} Hz (the tuning run's sample rate)",
        base.inner_rate_hz, d.sample_rate_hz));
  }
  for (const auto& [axis, key] : {std::pair{&d.azimuth, "controller.notch_azimuth"},
                                  std::pair{&d.elevation, "controller.notch_elevation"}}) {
    if (*axis && (*axis)->notches.size() > ctl::kMaxNotchesPerAxis) {
      return std::unexpected(fmt::format("{}: at most {} notches (got {})", key,
                                         ctl::kMaxNotchesPerAxis, (*axis)->notches.size()));
    }
  }
  config::GimbalConfig c = base;
  c.controller.xi = d.xi;
  if (d.azimuth) {
    c.controller.wn_a_hz = d.azimuth->wn_hz;
  }
  if (d.elevation) {
    c.controller.wn_e_hz = d.elevation->wn_hz;
  }
  const Eigen::Matrix2d m0 = ctl::linearize_at_paper_point(base.plant).M0_kg_m2;
  if (d.azimuth) {
    const double rest = m0(0, 0) - base.plant.J_Ga_a_kg_m2(2, 2);
    const double j_zz = d.azimuth->inertia_kg_m2 - rest;
    if (!(j_zz > 0.0)) {
      return std::unexpected(fmt::format(
          "plant.J_Ga_a_kg_m2: the fitted azimuth inertia {} kg m^2 is not above the rest of the "
          "azimuth joint's inertia in the base [plant] at elevation 0 ({} kg m^2: the elevation "
          "gimbal's J_Gm_zz and the mass offsets), so no J_Ga_a_kg_m2[2][2] > 0 gives it",
          d.azimuth->inertia_kg_m2, rest));
    }
    c.plant.J_Ga_a_kg_m2(2, 2) = j_zz;
    design_set_notches(d.azimuth->notches, c.controller.notch_a, c.controller.notch_count_a);
  }
  if (d.elevation) {
    const double rest = m0(1, 1) - base.plant.J_Gm_m_kg_m2(1, 1);
    const double j_yy = d.elevation->inertia_kg_m2 - rest;
    if (!(j_yy > 0.0)) {
      return std::unexpected(fmt::format(
          "plant.J_Gm_m_kg_m2: the fitted elevation inertia {} kg m^2 is not above the payload's "
          "mass offset term m_m (x_Gm^2 + z_Gm^2) = {} kg m^2 of the base [plant], so no "
          "J_Gm_m_kg_m2[1][1] > 0 gives it",
          d.elevation->inertia_kg_m2, rest));
    }
    c.plant.J_Gm_m_kg_m2(1, 1) = j_yy;
    design_set_notches(d.elevation->notches, c.controller.notch_e, c.controller.notch_count_e);
  }
  config::apply_derived(c);
  if (auto ok = config::validate_gimbal_config(c); !ok) {
    return std::unexpected("the overlay is out of range: " + ok.error());
  }
  const Eigen::Matrix2d m0_new = ctl::linearize_at_paper_point(c.plant).M0_kg_m2;
  for (const auto& [axis, index] : {std::pair{&d.azimuth, 0}, std::pair{&d.elevation, 1}}) {
    if (*axis && !(std::abs(m0_new(index, index) - (*axis)->inertia_kg_m2) <=
                   kDesignInertiaTolerance * (*axis)->inertia_kg_m2)) {
      return std::unexpected(
          fmt::format("the overlay's {} inertia M0 = {} kg m^2 misses the fit's {} kg m^2",
                      to_string((*axis)->axis), m0_new(index, index), (*axis)->inertia_kg_m2));
    }
  }
  return c;
}

std::expected<std::string, std::string> overlay_toml(const LoopDesign& d,
                                                     const config::GimbalConfig& base) {
  auto applied = apply_design(d, base);
  if (!applied) {
    return std::unexpected(applied.error());
  }
  const config::GimbalConfig& c = *applied;
  std::string s = fmt::format(
      "# gimbal-tune design: a config overlay for gimbal-fw / gimbal-sim --config, over the base\n"
      "# config it was made for. Loop at {} Hz: wn_hz {:.6g} (requested {:.6g}), xi {:.6g}, kp_d "
      "{:.6g} 1/s, ki_d {:.6g} 1/s^2.\n",
      d.sample_rate_hz, d.wn_hz, d.requested_wn_hz, d.xi, d.kp_discrete_1_s, d.ki_discrete_1_s2);
  if (d.lowered) {
    s += "# " + d.lowered_reason + "\n";
  }
  for (const auto* a : {&d.azimuth, &d.elevation}) {
    if (*a) {
      s += design_axis_comment(**a);
    }
  }
  s += "\n[plant]\n";
  if (d.azimuth) {
    s += "J_Ga_a_kg_m2 = " + design_matrix_toml(c.plant.J_Ga_a_kg_m2) + "\n";
  }
  if (d.elevation) {
    s += "J_Gm_m_kg_m2 = " + design_matrix_toml(c.plant.J_Gm_m_kg_m2) + "\n";
  }
  s += "\n[controller]\n";
  if (d.azimuth) {
    s += "wn_azimuth_hz = " + config::format_double(c.controller.wn_a_hz) + "\n";
  }
  if (d.elevation) {
    s += "wn_elevation_hz = " + config::format_double(c.controller.wn_e_hz) + "\n";
  }
  s += "xi = " + config::format_double(c.controller.xi) + "\n";
  if (d.azimuth) {
    s +=
        "notch_azimuth = " + design_notches_toml(c.controller.notch_a, c.controller.notch_count_a) +
        "\n";
  }
  if (d.elevation) {
    s += "notch_elevation = " +
         design_notches_toml(c.controller.notch_e, c.controller.notch_count_e) + "\n";
  }
  return s;
}

}  // namespace gimbal::tune
