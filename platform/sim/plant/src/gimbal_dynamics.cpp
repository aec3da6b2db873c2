// Newton-Euler dynamics of the two-gimbal chain t -> a -> m (Section 4, eqs. 2-3, 7-11, 27-28).
//
// Notation inside this file: f_X is the "specific force" demand of point X, a_X - g (inertial
// acceleration minus gravity), so that the force a joint must supply to a body is m (a_G - g)
// and gravity never needs a separate term. Every vector is in the frame named by its last
// suffix; the two rotations are applied component-wise (t_to_a = C_a_t = R3(psi_m)^T,
// a_to_m = C_m_a = R2(theta_m)^T) instead of building 3x3 matrices.
#include "gimbal/plant/gimbal_dynamics.hpp"

#include <cmath>

namespace gimbal::sim::plant {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct GimbalDynamics::Trig {
  double c_psi;
  double s_psi;
  double c_th;
  double s_th;

  explicit Trig(const GimbalState& s)
      : c_psi(std::cos(s.psi_m_rad)),
        s_psi(std::sin(s.psi_m_rad)),
        c_th(std::cos(s.theta_m_rad)),
        s_th(std::sin(s.theta_m_rad)) {}
  explicit Trig(double theta_m_rad)
      : c_psi(1.0), s_psi(0.0), c_th(std::cos(theta_m_rad)), s_th(std::sin(theta_m_rad)) {}

  /// C_a_t v = R3(psi_m)^T v
  [[nodiscard]] Vec3 t_to_a(const Vec3& v) const {
    return {c_psi * v.x() + s_psi * v.y(), -s_psi * v.x() + c_psi * v.y(), v.z()};
  }
  /// C_t_a v = R3(psi_m) v
  [[nodiscard]] Vec3 a_to_t(const Vec3& v) const {
    return {c_psi * v.x() - s_psi * v.y(), s_psi * v.x() + c_psi * v.y(), v.z()};
  }
  /// C_m_a v = R2(theta_m)^T v
  [[nodiscard]] Vec3 a_to_m(const Vec3& v) const {
    return {c_th * v.x() - s_th * v.z(), v.y(), s_th * v.x() + c_th * v.z()};
  }
  /// C_a_m v = R2(theta_m) v
  [[nodiscard]] Vec3 m_to_a(const Vec3& v) const {
    return {c_th * v.x() + s_th * v.z(), v.y(), -s_th * v.x() + c_th * v.z()};
  }
  /// The azimuth axis z_a seen in m: C_m_a e_z.
  [[nodiscard]] Vec3 z_a_m() const { return {-s_th, 0.0, c_th}; }
};

GimbalDynamics::GimbalDynamics(const ctl::GimbalParams& params)
    : params_(params),
      mr_Ga_a_kg_m_(params.m_a_kg * params.r_Ga_a_a_m),
      mr_Gm_m_kg_m_(params.m_m_kg * params.r_Gm_m_m_m),
      J_Gm_y_kg_m2_(params.J_Gm_m_kg_m2.col(1)) {
  const Vec3& r_Ga = params.r_Ga_a_a_m;
  const Vec3& r_Gm = params.r_Gm_m_m_m;
  M_aa_azimuth_body_kg_m2_ =
      params.J_Ga_a_kg_m2(2, 2) + params.m_a_kg * (r_Ga.x() * r_Ga.x() + r_Ga.y() * r_Ga.y());
  M_ee_kg_m2_ =
      params.J_Gm_m_kg_m2(1, 1) + params.m_m_kg * (r_Gm.x() * r_Gm.x() + r_Gm.z() * r_Gm.z());
}

// M = sum over bodies of Jw^T J Jw + m Jv^T Jv with the joint Jacobians (in m for body m):
// angular [z_a, e_y], CG velocity [z_a x rho, e_y x r_Gm], rho = r_Gm/a in m. The Newton-Euler
// projection below yields the same matrix; building it directly saves two recursions.
Eigen::Matrix2d GimbalDynamics::mass_matrix_kg_m2(const Trig& tr) const {
  const Vec3& r_Gm = params_.r_Gm_m_m_m;
  const Vec3 z_a = tr.z_a_m();
  const Vec3 rho_Gm_a_m = tr.a_to_m(params_.r_m_a_a_m) + r_Gm;
  const Vec3 v_a = z_a.cross(rho_Gm_a_m);    // CG velocity of m per unit psi_m_dot
  const Vec3 v_e(r_Gm.z(), 0.0, -r_Gm.x());  // e_y x r_Gm: per unit theta_m_dot
  const double m_m = params_.m_m_kg;
  Eigen::Matrix2d m;
  m(0, 0) =
      M_aa_azimuth_body_kg_m2_ + z_a.dot(params_.J_Gm_m_kg_m2 * z_a) + m_m * v_a.squaredNorm();
  m(0, 1) = z_a.dot(J_Gm_y_kg_m2_) + m_m * v_a.dot(v_e);
  m(1, 0) = m(0, 1);
  m(1, 1) = M_ee_kg_m2_;
  return m;
}

Eigen::Matrix2d GimbalDynamics::mass_matrix_kg_m2(double theta_m_rad) const {
  return mass_matrix_kg_m2(Trig(theta_m_rad));
}

// Newton-Euler recursion, outward kinematics then inward moments:
//   point a:  f_a = C_a_t [a_t + alpha_t x r_a_t + w_t x (w_t x r_a_t) - g_t]        (7)
//   body a:   w_a = C_a_t w_t + psid z,  alpha_a = C_a_t alpha_t + psidd z + w_a x psid z  (2)
//   point m:  f_m = C_m_a [f_a + alpha_a x r_m_a + w_a x (w_a x r_m_a)]               (10)
//   body m:   w_m = C_m_a w_a + thd y,   alpha_m = C_m_a alpha_a + thdd y + w_m x thd y  (3)
//   CGs:      f_G = f_joint + alpha x r_G + w x (w x r_G)                          (8), (11)
//   moments:  N_m = J_Gm alpha_m + w_m x J_Gm w_m + r_Gm x m_m f_Gm       (about m, in m)
//             N_a = J_Ga alpha_a + w_a x J_Ga w_a + r_Ga x m_a f_Ga
//                   + C_a_m N_m + r_m_a x C_a_m m_m f_Gm                  (about a, in a)
// The joint moments of (27) are N_m (on m from a) and N_a (on a+m from t): the elevation
// torque is N_m.y, the azimuth torque N_a.z.
Eigen::Vector2d GimbalDynamics::rigid_body_torques_N_m(const Trig& tr, const GimbalState& s,
                                                       const JointAccelerations& qdd,
                                                       const BaseMotion& base) const {
  const ctl::GimbalParams& p = params_;
  const double psid = s.psi_m_rate_rad_s;
  const double thd = s.theta_m_rate_rad_s;
  const Vec3& w_t = base.w_t_0_t_rad_s;
  const Vec3& alpha_t = base.alpha_t_0_t_rad_s2;
  const Vec3& r_a_t = p.r_a_t_t_m;

  const Vec3 g_t = p.g_m_s2 * base.C_n_t.row(2).transpose();  // C_n_t^T (0, 0, g)
  const Vec3 f_a_t = base.a_t_0_t_m_s2 + alpha_t.cross(r_a_t) + w_t.cross(w_t.cross(r_a_t)) - g_t;
  const Vec3 f_a_a = tr.t_to_a(f_a_t);

  const Vec3 w_a = tr.t_to_a(w_t) + Vec3(0.0, 0.0, psid);
  const Vec3 alpha_a = tr.t_to_a(alpha_t) + Vec3(w_a.y() * psid, -w_a.x() * psid, qdd.psi_m_rad_s2);
  const Vec3 f_m_a = f_a_a + alpha_a.cross(p.r_m_a_a_m) + w_a.cross(w_a.cross(p.r_m_a_a_m));
  const Vec3 f_Ga_a = f_a_a + alpha_a.cross(p.r_Ga_a_a_m) + w_a.cross(w_a.cross(p.r_Ga_a_a_m));

  const Vec3 w_m = tr.a_to_m(w_a) + Vec3(0.0, thd, 0.0);
  const Vec3 alpha_m = tr.a_to_m(alpha_a) + Vec3(-w_m.z() * thd, qdd.theta_m_rad_s2, w_m.x() * thd);
  const Vec3& r_Gm = p.r_Gm_m_m_m;
  const Vec3 f_Gm_m = tr.a_to_m(f_m_a) + alpha_m.cross(r_Gm) + w_m.cross(w_m.cross(r_Gm));

  const Mat3& J_m = p.J_Gm_m_kg_m2;
  const Mat3& J_a = p.J_Ga_a_kg_m2;
  const Vec3 N_m_m = J_m * alpha_m + w_m.cross(J_m * w_m) + mr_Gm_m_kg_m_.cross(f_Gm_m);
  const Vec3 F_m_a = tr.m_to_a(p.m_m_kg * f_Gm_m);  // force of a on m, in a
  const Vec3 N_a_a = J_a * alpha_a + w_a.cross(J_a * w_a) + mr_Ga_a_kg_m_.cross(f_Ga_a) +
                     tr.m_to_a(N_m_m) + p.r_m_a_a_m.cross(F_m_a);
  return {N_a_a.z(), N_m_m.y()};
}

JointAccelerations GimbalDynamics::accelerations(const GimbalState& s, const BaseMotion& base,
                                                 const JointTorques& u) const {
  const Trig tr(s);
  const Eigen::Vector2d h = rigid_body_torques_N_m(tr, s, JointAccelerations{}, base);
  const Eigen::Matrix2d m = mass_matrix_kg_m2(tr);
  const double r0 = u.tau_a_N_m - params_.b_a_N_m_s_rad * s.psi_m_rate_rad_s - h(0);
  const double r1 = u.tau_e_N_m - params_.b_e_N_m_s_rad * s.theta_m_rate_rad_s - h(1);
  const double inv_det = 1.0 / (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0));
  return {(m(1, 1) * r0 - m(0, 1) * r1) * inv_det, (m(0, 0) * r1 - m(1, 0) * r0) * inv_det};
}

JointTorques GimbalDynamics::inverse_dynamics(const GimbalState& s, const JointAccelerations& qdd,
                                              const BaseMotion& base) const {
  const Eigen::Vector2d tau = rigid_body_torques_N_m(Trig(s), s, qdd, base);
  return {tau(0) + params_.b_a_N_m_s_rad * s.psi_m_rate_rad_s,
          tau(1) + params_.b_e_N_m_s_rad * s.theta_m_rate_rad_s};
}

GimbalKinematics GimbalDynamics::kinematics(const GimbalState& s, const BaseMotion& base,
                                            const JointAccelerations& qdd) const {
  const Trig tr(s);
  const double psid = s.psi_m_rate_rad_s;
  const double thd = s.theta_m_rate_rad_s;
  GimbalKinematics k;
  k.w_a_0_a_rad_s = tr.t_to_a(base.w_t_0_t_rad_s) + Vec3(0.0, 0.0, psid);
  k.w_m_0_m_rad_s = tr.a_to_m(k.w_a_0_a_rad_s) + Vec3(0.0, thd, 0.0);
  const Vec3& w_a = k.w_a_0_a_rad_s;
  const Vec3& w_m = k.w_m_0_m_rad_s;
  const Vec3 alpha_a =
      tr.t_to_a(base.alpha_t_0_t_rad_s2) + Vec3(w_a.y() * psid, -w_a.x() * psid, qdd.psi_m_rad_s2);
  k.alpha_m_0_m_rad_s2 =
      tr.a_to_m(alpha_a) + Vec3(-w_m.z() * thd, qdd.theta_m_rad_s2, w_m.x() * thd);
  return k;
}

GimbalKinematics GimbalDynamics::kinematics(const GimbalState& s, const BaseMotion& base) const {
  return kinematics(s, base, JointAccelerations{});
}

GimbalKinematics GimbalDynamics::kinematics(const GimbalState& s, const BaseMotion& base,
                                            const JointTorques& u) const {
  return kinematics(s, base, accelerations(s, base, u));
}

double GimbalDynamics::mechanical_energy_fixed_base_J(const GimbalState& s,
                                                      const BaseMotion& base) const {
  const ctl::GimbalParams& p = params_;
  const Trig tr(s);
  // Point a is fixed: v_Ga = w_a x r_Ga, v_Gm = w_a x r_m_a + w_m x r_Gm.
  const Vec3 w_a(0.0, 0.0, s.psi_m_rate_rad_s);
  const Vec3 w_m = tr.a_to_m(w_a) + Vec3(0.0, s.theta_m_rate_rad_s, 0.0);
  const Vec3 v_Gm_m = tr.a_to_m(w_a.cross(p.r_m_a_a_m)) + w_m.cross(p.r_Gm_m_m_m);
  const double kinetic =
      0.5 * (w_a.dot(p.J_Ga_a_kg_m2 * w_a) + p.m_a_kg * w_a.cross(p.r_Ga_a_a_m).squaredNorm() +
             w_m.dot(p.J_Gm_m_kg_m2 * w_m) + p.m_m_kg * v_Gm_m.squaredNorm());
  // Potential m g (-z_n) of each CG, positions relative to point t.
  const Vec3 r_Ga_t_t = p.r_a_t_t_m + tr.a_to_t(p.r_Ga_a_a_m);
  const Vec3 r_Gm_t_t = p.r_a_t_t_m + tr.a_to_t(p.r_m_a_a_m + tr.m_to_a(p.r_Gm_m_m_m));
  const Vec3 down_t = base.C_n_t.row(2).transpose();  // z_n seen in t
  const double potential =
      -p.g_m_s2 * (p.m_a_kg * down_t.dot(r_Ga_t_t) + p.m_m_kg * down_t.dot(r_Gm_t_t));
  return kinetic + potential;
}

}  // namespace gimbal::sim::plant
