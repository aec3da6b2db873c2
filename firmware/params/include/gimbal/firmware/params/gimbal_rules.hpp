// The cross-key rules of the gimbal's sections, which no single key's range can say: the
// inertias, each loop's bandwidth against the inner rate, and the stabilizer's own design at
// the paper's linearization point (notches included). The config file's check
// (platform/config gimbal_config.cpp) words each for the user; a parameter set
// (param_service.hpp) must pass the same ones. Portable.
#pragma once

#include <Eigen/Core>

#include "gimbal/control/gimbal_params.hpp"
#include "gimbal/control/stabilizer.hpp"

namespace gimbal::config {

enum class InertiaProblem : unsigned char {
  kNone,
  kNotSymmetric,
  kNotPositiveDefinite,
  kMomentsOutOfLimits,  ///< a principal moment outside [kMinInertia_kg_m2, kMaxInertia_kg_m2]
};

/// A non-finite matrix is kNone here: its elements' ranges report it.
[[nodiscard]] InertiaProblem inertia_problem(const Eigen::Matrix3d& j_kg_m2);

/// The principal moments of j (ascending), for the message.
[[nodiscard]] Eigen::Vector3d principal_moments(const Eigen::Matrix3d& j_kg_m2);

/// wn_hz below half the inner rate (the file's rule for wn_hz and each axis's own).
[[nodiscard]] inline bool wn_below_half_rate(double wn_hz, double inner_rate_hz) {
  return !(wn_hz >= 0.5 * inner_rate_hz);
}

/// The first rule the sections break, as the key it names ("plant.J_Ga_a_kg_m2",
/// "controller.wn_hz", "controller"), or nullptr when none. controller.rate_hz is the inner rate.
[[nodiscard]] const char* gimbal_rule_problem(const ctl::GimbalParams& plant,
                                              const ctl::StabilizerConfig& controller);

}  // namespace gimbal::config
