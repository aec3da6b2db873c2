// The linear model of Section 5: x = [psi_m, theta_m, psi_m_dot, theta_m_dot],
// u = [tau_a, tau_e], y = [psi_m_dot, theta_m_dot]; x' = A_l x + B_l (u - tau_trim),
// y = C_l x, at the paper's linearization point (joint angles, rates and accelerations zero;
// vehicle and revolving base stationary and level, so the frames n, b, t, a, m are aligned).
// Near that point the joint dynamics are
//   M0 qdd + B_f qd + K_g q = tau - tau_trim,       q = [psi_m, theta_m]
// with M0 the 2x2 joint mass matrix, B_f = diag(b_a, b_e), K_g the gravity stiffness and
// tau_trim the torque that holds the mass imbalance against gravity at the point. Hence
//   A_l = [0 I; -M0^-1 K_g  -M0^-1 B_f],  B_l = [0; M0^-1],  C_l = [0 I].
// The plant is affine in u: A_l, B_l are the Jacobians at the equilibrium u = tau_trim (a
// numeric linearization of the nonlinear plant must be taken there; at u = 0 the term
// dM^-1/dq (u - tau_trim) adds to A_l).
//
// Closed form (derivation in docs/control.md; vectors in the frame of their last suffix, all
// frames aligned at the point; rho = r_m_a_a + r_Gm_m_m is G_m from the azimuth joint):
//   M0(0,0) = J_Ga_zz + m_a (x_Ga^2 + y_Ga^2) + J_Gm_zz + m_m (rho_x^2 + rho_y^2)
//   M0(1,1) = J_Gm_yy + m_m (x_Gm^2 + z_Gm^2)
//   M0(0,1) = M0(1,0) = J_Gm_yz - m_m rho_y z_Gm
//   K_g     = [0 0; 0 m_m g z_Gm]          (the azimuth axis is vertical: no gravity moment)
//   tau_trim = [0, m_m g x_Gm]             (gravity +z of n pulls a +x CG offset to -y)
#pragma once

#include <Eigen/Dense>

#include "gimbal/control/gimbal_params.hpp"

namespace gimbal::ctl {

struct LinearModel {
  Eigen::Matrix4d A_l = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 2> B_l = Eigen::Matrix<double, 4, 2>::Zero();  ///< per N m
  Eigen::Matrix<double, 2, 4> C_l = Eigen::Matrix<double, 2, 4>::Zero();
  Eigen::Matrix2d M0_kg_m2 = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d K_g_N_m_rad = Eigen::Matrix2d::Zero();
  Eigen::Vector2d tau_trim_N_m = Eigen::Vector2d::Zero();
};

/// Closed-form linearization of the rigid-body model at the paper's point. Pure. For a
/// degenerate body (det M0 = 0) A_l and B_l are not finite; the stabilizer's configure()
/// rejects such a model with kSingularModel.
[[nodiscard]] LinearModel linearize_at_paper_point(const GimbalParams& p);

}  // namespace gimbal::ctl
