// Rigid-body parameters of the two gimbals (Section 4). The same struct feeds the controller's
// linear model (control/linear_model.hpp) and the simulated plant (platform/sim/plant), so the
// model the controller inverts and the plant it drives cannot drift apart silently.
//
// Geometry (all lengths in metres, each vector in the frame named by its last suffix):
//   point t: origin of the revolving base frame (on the azimuth axis);
//   point a: azimuth joint origin, r_a_t_t from t;
//   point m: elevation joint origin (on the elevation axis), r_m_a_a from a;
//   G_a, G_m: centres of gravity, r_Ga_a_a from a and r_Gm_m_m from m.
// Inertia tensors are about each body's own centre of gravity, in its own frame.
// Defaults: a 22 kg sight (8 kg azimuth yoke, 14 kg elevation payload), a few millimetres of
// residual mass imbalance, as docs/parameters.md explains.
#pragma once

#include <Eigen/Dense>

namespace gimbal::ctl {

struct GimbalParams {
  double m_a_kg = 8.0;
  double m_m_kg = 14.0;
  Eigen::Matrix3d J_Ga_a_kg_m2 = (Eigen::Matrix3d() << 0.25, 0.0, 0.0,  //
                                  0.0, 0.20, 0.0,                       //
                                  0.0, 0.0, 0.30)
                                     .finished();
  Eigen::Matrix3d J_Gm_m_kg_m2 = (Eigen::Matrix3d() << 0.12, 0.004, 0.0,  //
                                  0.004, 0.18, 0.002,                     //
                                  0.0, 0.002, 0.16)
                                     .finished();
  Eigen::Vector3d r_a_t_t_m = Eigen::Vector3d(0.0, 0.0, -0.10);
  Eigen::Vector3d r_Ga_a_a_m = Eigen::Vector3d(0.003, -0.002, -0.08);
  Eigen::Vector3d r_m_a_a_m = Eigen::Vector3d(0.0, 0.0, -0.20);
  Eigen::Vector3d r_Gm_m_m_m = Eigen::Vector3d(0.004, 0.001, 0.003);
  double b_a_N_m_s_rad = 0.5;  ///< viscous friction, azimuth joint
  double b_e_N_m_s_rad = 0.3;  ///< viscous friction, elevation joint
  double g_m_s2 = 9.80665;     ///< gravity, along +z of n (NED)
  bool operator==(const GimbalParams&) const = default;
};

}  // namespace gimbal::ctl
