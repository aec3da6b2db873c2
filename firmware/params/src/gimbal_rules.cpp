#include "gimbal/firmware/params/gimbal_rules.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/firmware/params/gimbal_schema.hpp"

namespace gimbal::config {

InertiaProblem inertia_problem(const Eigen::Matrix3d& j) {
  if (!j.allFinite()) {
    return InertiaProblem::kNone;  // reported per element
  }
  const double scale = j.cwiseAbs().maxCoeff();
  if ((j - j.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    return InertiaProblem::kNotSymmetric;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(j);
  if (scale <= 0.0 || llt.info() != Eigen::Success ||
      llt.matrixL().toDenseMatrix().diagonal().minCoeff() <= 1e-12 * std::sqrt(scale)) {
    return InertiaProblem::kNotPositiveDefinite;
  }
  const Eigen::Vector3d moments = principal_moments(j);
  if (moments.minCoeff() < kMinInertia_kg_m2 || moments.maxCoeff() > kMaxInertia_kg_m2) {
    return InertiaProblem::kMomentsOutOfLimits;
  }
  return InertiaProblem::kNone;
}

Eigen::Vector3d principal_moments(const Eigen::Matrix3d& j) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j, Eigen::EigenvaluesOnly).eigenvalues();
}

const char* gimbal_rule_problem(const ctl::GimbalParams& plant,
                                const ctl::StabilizerConfig& controller) {
  const double inner_rate_hz = controller.rate_hz;
  if (!wn_below_half_rate(controller.wn_hz, inner_rate_hz)) {
    return "controller.wn_hz";
  }
  if (!wn_below_half_rate(controller.wn_a_hz, inner_rate_hz)) {
    return "controller.wn_azimuth_hz";
  }
  if (!wn_below_half_rate(controller.wn_e_hz, inner_rate_hz)) {
    return "controller.wn_elevation_hz";
  }
  if (inertia_problem(plant.J_Ga_a_kg_m2) != InertiaProblem::kNone) {
    return "plant.J_Ga_a_kg_m2";
  }
  if (inertia_problem(plant.J_Gm_m_kg_m2) != InertiaProblem::kNone) {
    return "plant.J_Gm_m_kg_m2";
  }
  ctl::Stabilizer stabilizer;
  if (stabilizer.configure(controller, ctl::linearize_at_paper_point(plant)) !=
      ctl::StabilizerStatus::kOk) {
    return "controller";
  }
  return nullptr;
}

}  // namespace gimbal::config
