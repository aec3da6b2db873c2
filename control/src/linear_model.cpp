// Closed-form linearization at the paper's point; see linear_model.hpp for the formulas and
// docs/control.md for their derivation (Lagrange form of the Newton-Euler equations (27)).
#include "gimbal/control/linear_model.hpp"

namespace gimbal::ctl {

LinearModel linearize_at_paper_point(const GimbalParams& p) {
  const Eigen::Vector3d& r_Ga = p.r_Ga_a_a_m;
  const Eigen::Vector3d& r_Gm = p.r_Gm_m_m_m;
  const Eigen::Vector3d rho = p.r_m_a_a_m + r_Gm;  // G_m from the azimuth joint point a
  const Eigen::Matrix3d& J_a = p.J_Ga_a_kg_m2;
  const Eigen::Matrix3d& J_m = p.J_Gm_m_kg_m2;

  LinearModel lm;
  Eigen::Matrix2d& M0 = lm.M0_kg_m2;
  // Azimuth rate psi_m_dot spins both bodies about z through a; elevation rate theta_m_dot
  // spins m about y through m. M0 = sum over bodies of m Jv^T Jv + Jw^T J_G Jw with
  // Jv = [z x rho_G, y x r_G] and Jw = [z, y] at the aligned point.
  M0(0, 0) = J_a(2, 2) + p.m_a_kg * (r_Ga.x() * r_Ga.x() + r_Ga.y() * r_Ga.y()) + J_m(2, 2) +
             p.m_m_kg * (rho.x() * rho.x() + rho.y() * rho.y());
  M0(1, 1) = J_m(1, 1) + p.m_m_kg * (r_Gm.x() * r_Gm.x() + r_Gm.z() * r_Gm.z());
  // (z x rho) . (y x r_Gm) = -rho_y z_Gm; Jw cross term: z^T J_m y = J_m(2,1).
  M0(0, 1) = J_m(2, 1) - p.m_m_kg * rho.y() * r_Gm.z();
  M0(1, 0) = M0(0, 1);

  // Potential V = -g m_m (z of G_m in n) + const = -g m_m (-sin(theta) x_Gm + cos(theta) z_Gm);
  // tau_trim = dV/dq and K_g = d2V/dq2 at q = 0 (psi_m does not enter: vertical axis).
  const double w_m_N = p.m_m_kg * p.g_m_s2;
  lm.K_g_N_m_rad = Eigen::Matrix2d::Zero();
  lm.K_g_N_m_rad(1, 1) = w_m_N * r_Gm.z();
  lm.tau_trim_N_m = Eigen::Vector2d(0.0, w_m_N * r_Gm.x());

  const Eigen::Matrix2d M0_inv = M0.inverse();
  const Eigen::Matrix2d B_f = Eigen::Vector2d(p.b_a_N_m_s_rad, p.b_e_N_m_s_rad).asDiagonal();
  lm.A_l.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity();
  lm.A_l.bottomLeftCorner<2, 2>() = -M0_inv * lm.K_g_N_m_rad;
  lm.A_l.bottomRightCorner<2, 2>() = -M0_inv * B_f;
  lm.B_l.bottomRows<2>() = M0_inv;
  lm.C_l.rightCols<2>() = Eigen::Matrix2d::Identity();
  return lm;
}

}  // namespace gimbal::ctl
