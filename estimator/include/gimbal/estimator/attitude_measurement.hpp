// The measured sight-line attitude of eqs. (22)-(23) and its noise.
//
//   C_mea^(n,m) = C^(n,b)(INS Euler angles) * C^(b,m)(encoders)
//
// With the project's error convention (docs/conventions.md) C_mea = (I + [dpsi_mea x]) C, and
// to first order
//   dpsi_mea = J_ins [d_roll, d_pitch, d_yaw] + C^(n,m) J_enc [d_psi_t, d_psi_m, d_theta_m]
//   J_ins = [R3(psi) R2(theta) e1,  R3(psi) e2,  e3]               (columns, in n)
//   J_enc = [R2(theta_m)^T e3,  R2(theta_m)^T e3,  e2]             (columns, in m)
// so the measurement noise covariance in n is R = J_ins R_euler J_ins^T + C J_enc R_enc J_enc^T
// C^T.
#pragma once

#include "gimbal/estimator/frames.hpp"

namespace gimbal::est {

/// One INS attitude message with the encoder angles at its validity time.
struct AttitudeMeasurement {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  JointAngles joints{};
};

/// Eq. (22): C_mea^(n,m).
[[nodiscard]] inline Mat3 measured_C_n_m(const AttitudeMeasurement& z) {
  return C_n_b_from_euler(z.roll_rad, z.pitch_rad, z.yaw_rad) * C_b_m(z.joints);
}

/// J_ins: the rotation error in n of measured_C_n_m per error of the INS's [roll, pitch, yaw].
[[nodiscard]] inline Mat3 ins_euler_jacobian_n(const AttitudeMeasurement& z) {
  const Mat3 r3 = R3(z.yaw_rad);
  Mat3 j_ins;
  j_ins.col(0) = r3 * R2(z.pitch_rad).col(0);
  j_ins.col(1) = r3.col(1);
  j_ins.col(2) = Vec3::UnitZ();
  return j_ins;
}

/// Covariance (in n) of the rotation error of measured_C_n_m.
[[nodiscard]] inline Mat3 measurement_covariance_n(const AttitudeMeasurement& z,
                                                   const Vec3& euler_sigma_rad,
                                                   const Vec3& encoder_sigma_rad) {
  const Mat3 j_ins = ins_euler_jacobian_n(z);
  const Vec3 z_a_in_m = R2(z.joints.theta_m_rad).transpose().col(2);
  Mat3 j_enc;
  j_enc.col(0) = z_a_in_m;
  j_enc.col(1) = z_a_in_m;
  j_enc.col(2) = Vec3::UnitY();
  const Mat3 c_n_m = measured_C_n_m(z);
  const Mat3 j_enc_n = c_n_m * j_enc;
  return j_ins * euler_sigma_rad.cwiseAbs2().asDiagonal() * j_ins.transpose() +
         j_enc_n * encoder_sigma_rad.cwiseAbs2().asDiagonal() * j_enc_n.transpose();
}

}  // namespace gimbal::est
