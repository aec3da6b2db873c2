// Rotation conventions of the whole project (docs/conventions.md says the same in prose and
// tests/estimator/rotation_test.cpp pins it).
//
// - R1, R2, R3 are the ACTIVE elementary rotations about axes 1, 2, 3 (right-handed):
//   R3(d) = [c -s 0; s c 0; 0 0 1]. This is the paper's eq. (2.a): R3(-psi_t) maps base-frame
//   vectors into the revolving-base frame, i.e. C^(t,b) = R3(psi_t)^T.
// - A DCM `C_x_y` (C^(x,y)) maps vectors expressed in frame y into frame x: v_x = C_x_y * v_y.
//   Chains compose left to right: C_n_m = C_n_b * C_b_t * C_t_m.
// - skew(v) * w == v.cross(w); vee(skew(v)) == v.
// - exp_so3(phi) = I + sin|phi|/|phi| [phi x] + (1 - cos|phi|)/|phi|^2 [phi x]^2 (Rodrigues);
//   log_so3 is its inverse on rotations of angle < pi.
//
// Pure header: no heap, no exceptions, no I/O.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace gimbal::est {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

[[nodiscard]] inline Mat3 R1(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Mat3 r;
  r << 1.0, 0.0, 0.0,  //
      0.0, c, -s,      //
      0.0, s, c;
  return r;
}

[[nodiscard]] inline Mat3 R2(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Mat3 r;
  r << c, 0.0, s,     //
      0.0, 1.0, 0.0,  //
      -s, 0.0, c;
  return r;
}

[[nodiscard]] inline Mat3 R3(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Mat3 r;
  r << c, -s, 0.0,  //
      s, c, 0.0,    //
      0.0, 0.0, 1.0;
  return r;
}

/// skew(v) * w == v x w.
[[nodiscard]] inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return s;
}

/// Inverse of skew() on the antisymmetric part: vee(skew(v)) == v; for a general matrix it
/// returns the vector of (M - M^T)/2, i.e. [M(2,1)-M(1,2), M(0,2)-M(2,0), M(1,0)-M(0,1)]/2.
/// These are the paper's M(3,2), M(1,3), M(2,1) of eq. (26), symmetrised.
[[nodiscard]] inline Vec3 vee(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

/// Exact rotation for a rotation vector (Rodrigues), with a Taylor form near zero.
[[nodiscard]] inline Mat3 exp_so3(const Vec3& phi_rad) {
  const double a2 = phi_rad.squaredNorm();
  const Mat3 k = skew(phi_rad);
  double s_over_a = 0.0;
  double one_minus_c_over_a2 = 0.0;
  if (a2 < 1e-8) {
    s_over_a = 1.0 - a2 / 6.0 + a2 * a2 / 120.0;
    one_minus_c_over_a2 = 0.5 - a2 / 24.0 + a2 * a2 / 720.0;
  } else {
    const double a = std::sqrt(a2);
    s_over_a = std::sin(a) / a;
    one_minus_c_over_a2 = (1.0 - std::cos(a)) / a2;
  }
  return Mat3::Identity() + s_over_a * k + one_minus_c_over_a2 * (k * k);
}

/// Rotation vector of a rotation matrix (angle in [0, pi)); inverse of exp_so3.
[[nodiscard]] inline Vec3 log_so3(const Mat3& c) {
  const double cos_a = std::clamp(0.5 * (c.trace() - 1.0), -1.0, 1.0);
  const double a = std::acos(cos_a);
  const Vec3 v = vee(c);  // = sin(a) * axis
  if (a < 1e-6) {
    return v * (1.0 + a * a / 6.0);
  }
  if (a > 3.14159) {
    // Near pi the antisymmetric part vanishes: take the axis from the symmetric part.
    const Mat3 b = 0.5 * (c + Mat3::Identity());
    Eigen::Index i = 0;
    b.diagonal().maxCoeff(&i);
    Vec3 axis = b.col(i) / std::sqrt(std::max(b(i, i), 1e-300));
    if (axis.dot(v) < 0.0) {
      axis = -axis;
    }
    return a * axis.normalized();
  }
  return v * (a / std::sin(a));
}

/// Nearest rotation (in the Frobenius sense, first-order iteration is enough for the drift of
/// one step): C <- C - 0.5 * C (C^T C - I), applied twice.
[[nodiscard]] inline Mat3 orthonormalize(const Mat3& c) {
  Mat3 r = c;
  for (int i = 0; i < 2; ++i) {
    r = r - 0.5 * r * (r.transpose() * r - Mat3::Identity());
  }
  return r;
}

/// Host vehicle attitude: C^(n,b) = R3(psi) R2(theta) R1(phi) (eq. 1 frame chain).
[[nodiscard]] inline Mat3 C_n_b_from_euler(double roll_rad, double pitch_rad, double yaw_rad) {
  return R3(yaw_rad) * R2(pitch_rad) * R1(roll_rad);
}

/// Euler angles (roll, pitch, yaw) of C^(n,b) = R3(yaw) R2(pitch) R1(roll).
[[nodiscard]] inline Vec3 euler_from_C_n_b(const Mat3& c_n_b) {
  const double pitch = -std::asin(std::clamp(c_n_b(2, 0), -1.0, 1.0));
  const double roll = std::atan2(c_n_b(2, 1), c_n_b(2, 2));
  const double yaw = std::atan2(c_n_b(1, 0), c_n_b(0, 0));
  return {roll, pitch, yaw};
}

/// Body rate from Euler angle rates for C^(n,b) = R3(psi) R2(theta) R1(phi):
/// w_b_n_b = E(phi, theta) * [phi_dot, theta_dot, psi_dot].
[[nodiscard]] inline Mat3 euler_rate_matrix(double roll_rad, double pitch_rad) {
  const double sp = std::sin(roll_rad);
  const double cp = std::cos(roll_rad);
  const double st = std::sin(pitch_rad);
  const double ct = std::cos(pitch_rad);
  Mat3 e;
  e << 1.0, 0.0, -st,    //
      0.0, cp, sp * ct,  //
      0.0, -sp, cp * ct;
  return e;
}

}  // namespace gimbal::est
