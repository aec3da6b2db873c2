// Rigid-body Newton-Euler dynamics of the azimuth (a) and elevation (m) gimbals on the moving
// revolving base (t), Section 4, eqs. (27)-(28). Host-only simulation code (tools/).
//
// The base is driven kinematically (the vehicle and the revolving base follow the scenario's
// motion whatever the gimbals do); the two joint angles psi_m, theta_m are the plant's degrees
// of freedom. Joint moments: tau_a - b_a psi_m_dot about z_a, tau_e - b_e theta_m_dot about y_m.
//
// Conventions (gimbal/estimator/frames.hpp): C_t_a = R3(psi_m), C_a_m = R2(theta_m), R_i active,
// C_x_y maps y-vectors into x. Signs that follow from them:
//   - positive tau_a accelerates psi_m positively (about +z_a, i.e. clockwise seen from above
//     when z_t points down, as in NED);
//   - positive tau_e accelerates theta_m positively (about +y_m), which raises the boresight
//     x_m (nose up, away from +z of a level base);
//   - with a level base and a CG forward of the elevation axis (r_Gm_m_m.x > 0) gravity pulls
//     the nose down: the holding torque is tau_e = +m_m g (r_x cos(theta_m) + r_z sin(theta_m)).
//
// How it is computed: a Newton-Euler recursion (base -> a -> m) gives the joint torques for
// given joint accelerations (inverse dynamics, the azimuth torque as the z_a moment on bodies
// a+m about point a, the elevation torque as the y_m moment on body m about point m); its
// acceleration-dependent part is the 2x2 joint mass matrix, which depends on theta_m only and
// is built in closed form. accelerations() solves M qdd = tau - B_f qd - h(q, qd, base).
// Fixed-size types only, no heap; one call is a few hundred floating-point operations.
#pragma once

#include <Eigen/Dense>

#include "gimbal/control/gimbal_params.hpp"

namespace gimbal::sim::plant {

/// Kinematics of the revolving base t with respect to inertial space at one instant.
struct BaseMotion {
  Eigen::Matrix3d C_n_t = Eigen::Matrix3d::Identity();  ///< for gravity: g is +z of n
  Eigen::Vector3d w_t_0_t_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_t_0_t_rad_s2 = Eigen::Vector3d::Zero();
  /// inertial acceleration of point t (origin of frame t), in t, gravity excluded
  Eigen::Vector3d a_t_0_t_m_s2 = Eigen::Vector3d::Zero();
};

struct GimbalState {
  double psi_m_rad = 0.0;
  double theta_m_rad = 0.0;
  double psi_m_rate_rad_s = 0.0;
  double theta_m_rate_rad_s = 0.0;
};

struct JointTorques {
  double tau_a_N_m = 0.0;
  double tau_e_N_m = 0.0;
};

struct JointAccelerations {
  double psi_m_rad_s2 = 0.0;
  double theta_m_rad_s2 = 0.0;
};

/// Everything a caller may want at one instant besides the accelerations.
struct GimbalKinematics {
  Eigen::Vector3d w_a_0_a_rad_s;
  Eigen::Vector3d w_m_0_m_rad_s;  ///< what the DTG on m senses (its y, z components)
  Eigen::Vector3d alpha_m_0_m_rad_s2;
};

class GimbalDynamics {
 public:
  explicit GimbalDynamics(const ctl::GimbalParams& params);

  /// Eq. (28) solved for the joint accelerations. The mass matrix is positive definite for
  /// any physical parameter set, so this always succeeds.
  [[nodiscard]] JointAccelerations accelerations(const GimbalState& s, const BaseMotion& base,
                                                 const JointTorques& u) const;

  /// Inverse dynamics: the motor torques (viscous friction included) that produce the joint
  /// accelerations qdd in state s on the given base. accelerations(s, base,
  /// inverse_dynamics(s, qdd, base)) == qdd to rounding.
  [[nodiscard]] JointTorques inverse_dynamics(const GimbalState& s, const JointAccelerations& qdd,
                                              const BaseMotion& base) const;

  /// The 2x2 joint mass matrix M(theta_m) of M qdd + ... = tau, rows/columns [psi_m, theta_m]
  /// (it does not depend on psi_m nor on the base). Symmetric positive definite.
  [[nodiscard]] Eigen::Matrix2d mass_matrix_kg_m2(double theta_m_rad) const;

  /// Inertial rates of a and m for a state (eqs. 2.c, 3.a; agrees with est::chain_rates).
  /// alpha_m_0_m here is the part due to the base and the joint rates only: the joint
  /// accelerations are taken as zero. Use one of the overloads below for the full value.
  [[nodiscard]] GimbalKinematics kinematics(const GimbalState& s, const BaseMotion& base) const;
  /// Same, with alpha_m_0_m (eq. 3.b) for the given joint accelerations.
  [[nodiscard]] GimbalKinematics kinematics(const GimbalState& s, const BaseMotion& base,
                                            const JointAccelerations& qdd) const;
  /// Same, with the joint accelerations the torques u produce (calls accelerations()).
  [[nodiscard]] GimbalKinematics kinematics(const GimbalState& s, const BaseMotion& base,
                                            const JointTorques& u) const;

  /// Kinetic plus gravitational potential energy of both gimbals, for a base fixed in inertial
  /// space (used to check that the free, frictionless plant conserves energy). Only
  /// base.C_n_t is used (w_t, alpha_t and a_t are taken as zero). Kinetic energy: translation
  /// of both CGs plus rotation about them; potential: m g (-z_n of the CG), measured from
  /// point t.
  [[nodiscard]] double mechanical_energy_fixed_base_J(const GimbalState& s,
                                                      const BaseMotion& base) const;

  [[nodiscard]] const ctl::GimbalParams& params() const { return params_; }

 private:
  struct Trig;  ///< sines and cosines of the joint angles, computed once per call

  /// Rigid-body joint moments M(q) qdd + h(q, qd, base), friction excluded.
  [[nodiscard]] Eigen::Vector2d rigid_body_torques_N_m(const Trig& tr, const GimbalState& s,
                                                       const JointAccelerations& qdd,
                                                       const BaseMotion& base) const;
  [[nodiscard]] Eigen::Matrix2d mass_matrix_kg_m2(const Trig& tr) const;

  ctl::GimbalParams params_;
  // Constants precomputed from params_ (see the constructor).
  Eigen::Vector3d mr_Ga_a_kg_m_;          ///< m_a r_Ga_a_a
  Eigen::Vector3d mr_Gm_m_kg_m_;          ///< m_m r_Gm_m_m
  Eigen::Vector3d J_Gm_y_kg_m2_;          ///< J_Gm e_y (column 2)
  double M_aa_azimuth_body_kg_m2_ = 0.0;  ///< J_Ga_zz + m_a (x^2 + y^2) of r_Ga
  double M_ee_kg_m2_ = 0.0;               ///< J_Gm_yy + m_m (x^2 + z^2) of r_Gm
};

}  // namespace gimbal::sim::plant
