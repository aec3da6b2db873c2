// The named motion profiles. "paper" is Section 6 of the paper verbatim.
#include <array>
#include <numbers>
#include <string>
#include <utility>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/motion.hpp"

namespace gimbal::sim {

namespace {

using est::units::kDeg;
constexpr double kPi = std::numbers::pi;

constexpr std::array<std::string_view, 3> kPresetNames = {"paper", "static", "rough"};

SineTerm deg(double amplitude_deg, double omega_rad_s, double phase_rad = 0.0) {
  return SineTerm{amplitude_deg * kDeg, omega_rad_s, phase_rad};
}

MotionProfile rough_motion() {
  MotionProfile m;
  m.roll.terms = {deg(4.5, 0.6), deg(3.0, 0.3), deg(0.6, 2.1, 0.4)};
  m.pitch.terms = {deg(-4.5, 0.6), deg(3.0, 0.3), deg(0.6, 1.7, 1.1)};
  m.yaw.terms = {deg(4.5, 0.6, kPi / 3.0), deg(3.0, 0.3, kPi / 3.0), deg(0.4, 1.3, 2.0)};
  m.psi_t.terms = {deg(0.3, 60.0, kPi / 4.0)};
  m.structural = {deg(0.03, 101.0), deg(0.0005, 258.0)};
  m.linear_accel_terms = {AccelSineTerm{Eigen::Vector3d(0.3, 0.3, 1.5), 6.0, 0.0},
                          AccelSineTerm{Eigen::Vector3d(0.0, 0.0, 0.5), 25.0, 0.7}};
  return m;
}

}  // namespace

MotionProfile paper_motion() {
  MotionProfile m;
  m.roll.terms = {deg(1.5, 0.6), deg(1.0, 0.3)};
  m.pitch.terms = {deg(-1.5, 0.6), deg(1.0, 0.3)};
  m.yaw.terms = {deg(1.5, 0.6, kPi / 3.0), deg(1.0, 0.3, kPi / 3.0)};
  m.psi_t.terms = {deg(0.1, 60.0, kPi / 4.0)};
  m.structural = {deg(0.01, 101.0), deg(0.0001, 258.0)};
  return m;
}

std::span<const std::string_view> motion_preset_names() { return kPresetNames; }

std::expected<MotionProfile, std::string> motion_preset(std::string_view name) {
  if (name == "paper") {
    return paper_motion();
  }
  if (name == "static") {
    return MotionProfile{};
  }
  if (name == "rough") {
    return rough_motion();
  }
  std::string msg = "unknown motion preset '" + std::string(name) + "' (known:";
  for (const std::string_view known : kPresetNames) {
    msg += " ";
    msg += known;
  }
  msg += ")";
  return std::unexpected(std::move(msg));
}

}  // namespace gimbal::sim
