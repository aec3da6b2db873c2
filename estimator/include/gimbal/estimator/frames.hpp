// The frame chain of Section 2: navigation n (NED, taken as inertial 0 apart from the earth
// rate), vehicle body b, revolving base t, azimuth a, elevation/sight m.
//
//   C_n_b = R3(psi) R2(theta) R1(phi)       host INS Euler angles
//   C_b_t = R3(psi_t)                       revolving-base encoder
//   C_t_a = R3(psi_m)                       azimuth encoder
//   C_a_m = R2(theta_m)                     elevation encoder (the paper prints R3: a typo)
//
// The sight line (boresight) is the x axis of m. Rates: w_x_y_z is the angular rate of frame x
// with respect to y, expressed in z (e.g. w_m_0_m is the paper's omega_{m/0}^{(m)}).
#pragma once

#include "gimbal/estimator/rotation.hpp"

namespace gimbal::est {

/// The three encoder angles of the chain b -> t -> a -> m.
struct JointAngles {
  double psi_t_rad = 0.0;    ///< revolving base w.r.t. body, about z_b
  double psi_m_rad = 0.0;    ///< azimuth gimbal w.r.t. revolving base, about z_t
  double theta_m_rad = 0.0;  ///< elevation gimbal w.r.t. azimuth gimbal, about y_a
};

/// Joint angle rates, same order as JointAngles.
struct JointRates {
  double psi_t_rad_s = 0.0;
  double psi_m_rad_s = 0.0;
  double theta_m_rad_s = 0.0;
};

[[nodiscard]] inline Mat3 C_b_t(const JointAngles& j) { return R3(j.psi_t_rad); }
[[nodiscard]] inline Mat3 C_t_a(const JointAngles& j) { return R3(j.psi_m_rad); }
[[nodiscard]] inline Mat3 C_a_m(const JointAngles& j) { return R2(j.theta_m_rad); }
/// C^(t,m) = R3(psi_m) R2(theta_m).
[[nodiscard]] inline Mat3 C_t_m(const JointAngles& j) { return C_t_a(j) * C_a_m(j); }
/// C^(b,m) = C^(b,t) C^(t,m); eq. (23) is its transpose C^(m,b).
[[nodiscard]] inline Mat3 C_b_m(const JointAngles& j) { return C_b_t(j) * C_t_m(j); }

/// Inertial rates of every frame of the chain, each in its own frame (eqs. 1-3.a).
struct ChainRates {
  Vec3 w_b_0_b;
  Vec3 w_t_0_t;
  Vec3 w_a_0_a;
  Vec3 w_m_0_m;
};

/// Eqs. (2.a), (2.c), (3.a): propagate the body's inertial rate up the chain.
[[nodiscard]] inline ChainRates chain_rates(const Vec3& w_b_0_b, const JointAngles& j,
                                            const JointRates& jd) {
  ChainRates r;
  r.w_b_0_b = w_b_0_b;
  r.w_t_0_t = jd.psi_t_rad_s * Vec3::UnitZ() + C_b_t(j).transpose() * w_b_0_b;
  r.w_a_0_a = jd.psi_m_rad_s * Vec3::UnitZ() + C_t_a(j).transpose() * r.w_t_0_t;
  r.w_m_0_m = jd.theta_m_rad_s * Vec3::UnitY() + C_a_m(j).transpose() * r.w_a_0_a;
  return r;
}

/// Eq. (4): the sight's roll rate p_m rebuilt from the body rates p, q (INS, inertial), the
/// encoder angles and the measured yaw rate r_m of the sight (DTG):
///   p_m = [cos(psi_t + psi_m) p + sin(psi_t + psi_m) q] / cos(theta_m) - r_m tan(theta_m).
/// Valid for |theta_m| < 90 deg; the caller keeps the elevation inside its mechanical range.
[[nodiscard]] inline double roll_rate_from_kinematics(double p_rad_s, double q_rad_s,
                                                      double r_m_rad_s, const JointAngles& j) {
  const double a = j.psi_t_rad + j.psi_m_rad;
  const double c = std::cos(j.theta_m_rad);
  return (std::cos(a) * p_rad_s + std::sin(a) * q_rad_s) / c - r_m_rad_s * std::tan(j.theta_m_rad);
}

/// The earth's rotation rate (WGS-84).
inline constexpr double kEarthRate_rad_s = 7.292115e-5;

/// Earth rate in the navigation frame (NED) at a geodetic latitude.
[[nodiscard]] inline Vec3 earth_rate_n(double latitude_rad) {
  return kEarthRate_rad_s * Vec3(std::cos(latitude_rad), 0.0, -std::sin(latitude_rad));
}

}  // namespace gimbal::est
