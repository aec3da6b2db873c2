#include "gimbal/scenario/motion.hpp"

#include <cmath>
#include <utility>

#include "gimbal/estimator/frames.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/scenario/motion_track.hpp"

namespace gimbal::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

AngleState evaluate_terms(std::span<const SineTerm> terms, double t_s) {
  AngleState s;
  for (const SineTerm& term : terms) {
    const double arg = term.omega_rad_s * t_s + term.phase_rad;
    const double sn = std::sin(arg);
    const double cs = std::cos(arg);
    const double aw = term.amplitude_rad * term.omega_rad_s;
    s.angle_rad += term.amplitude_rad * sn;
    s.rate_rad_s += aw * cs;
    s.accel_rad_s2 -= aw * term.omega_rad_s * sn;
  }
  return s;
}

AngleState evaluate_angle(const AngleProfile& profile, double t_s) {
  AngleState s = evaluate_terms(profile.terms, t_s);
  s.angle_rad += profile.offset_rad;
  return s;
}

namespace {

AngleState plus(AngleState a, const AngleState& b) {
  a.angle_rad += b.angle_rad;
  a.rate_rad_s += b.rate_rad_s;
  a.accel_rad_s2 += b.accel_rad_s2;
  return a;
}

// Sines and cosines of the three Euler angles, computed once per sample.
struct EulerTrig {
  double sp, cp, st, ct, sy, cy;
};

// C^(n,b) = R3(psi) R2(theta) R1(phi), the product of est::C_n_b_from_euler written out.
Matrix3d C_n_b_of(const EulerTrig& e) {
  Matrix3d c;
  c << e.cy * e.ct, e.cy * e.st * e.sp - e.sy * e.cp, e.cy * e.st * e.cp + e.sy * e.sp,  //
      e.sy * e.ct, e.sy * e.st * e.sp + e.cy * e.cp, e.sy * e.st * e.cp - e.cy * e.sp,   //
      -e.st, e.ct * e.sp, e.ct * e.cp;
  return c;
}

// est::euler_rate_matrix(phi, theta) from its sines and cosines.
Matrix3d euler_rate_matrix_of(const EulerTrig& e) {
  Matrix3d m;
  m << 1.0, 0.0, -e.st,        //
      0.0, e.cp, e.sp * e.ct,  //
      0.0, -e.sp, e.cp * e.ct;
  return m;
}

// Its time derivative.
Matrix3d euler_rate_matrix_dot(const EulerTrig& e, double roll_rate, double pitch_rate) {
  const double pd = roll_rate;
  const double td = pitch_rate;
  Matrix3d m;
  m << 0.0, 0.0, -e.ct * td,                                 //
      0.0, -e.sp * pd, e.cp * e.ct * pd - e.sp * e.st * td,  //
      0.0, -e.cp * pd, -e.sp * e.ct * pd - e.cp * e.st * td;
  return m;
}

}  // namespace

VehicleMotion::VehicleMotion(MotionProfile profile, bool earth_rate_enabled, double latitude_rad)
    : VehicleMotion(std::move(profile), nullptr, earth_rate_enabled, latitude_rad) {}

VehicleMotion::VehicleMotion(MotionProfile profile, std::shared_ptr<const MotionTrack> track,
                             bool earth_rate_enabled, double latitude_rad)
    : profile_(std::move(profile)), track_(std::move(track)) {
  if (earth_rate_enabled) {
    w_n_0_n_rad_s_ = est::earth_rate_n(latitude_rad);
  }
}

Matrix3d VehicleMotion::C_0_n(double t_s) const { return est::exp_so3(t_s * w_n_0_n_rad_s_); }

MotionSample VehicleMotion::sample(double t_s) const {
  MotionSample s;
  s.t_s = t_s;
  const AngleState delta = evaluate_terms(profile_.structural, t_s);
  if (track_) {
    // The recording holds its own structural motion.
    s.roll = track_->roll(t_s);
    s.pitch = track_->pitch(t_s);
    s.yaw = track_->yaw(t_s);
    s.psi_t =
        track_->has_psi_t() ? track_->psi_t(t_s) : plus(evaluate_angle(profile_.psi_t, t_s), delta);
  } else {
    s.roll = plus(evaluate_angle(profile_.roll, t_s), delta);
    s.pitch = plus(evaluate_angle(profile_.pitch, t_s), delta);
    s.yaw = plus(evaluate_angle(profile_.yaw, t_s), delta);
    s.psi_t = plus(evaluate_angle(profile_.psi_t, t_s), delta);
  }

  // Vehicle attitude and its rate with respect to n.
  const EulerTrig trig{std::sin(s.roll.angle_rad),  std::cos(s.roll.angle_rad),
                       std::sin(s.pitch.angle_rad), std::cos(s.pitch.angle_rad),
                       std::sin(s.yaw.angle_rad),   std::cos(s.yaw.angle_rad)};
  s.C_n_b = C_n_b_of(trig);
  const Vector3d euler_rate(s.roll.rate_rad_s, s.pitch.rate_rad_s, s.yaw.rate_rad_s);
  const Vector3d euler_accel(s.roll.accel_rad_s2, s.pitch.accel_rad_s2, s.yaw.accel_rad_s2);
  const Matrix3d e = euler_rate_matrix_of(trig);
  s.w_b_n_b_rad_s = e * euler_rate;
  s.alpha_b_n_b_rad_s2 =
      euler_rate_matrix_dot(trig, s.roll.rate_rad_s, s.pitch.rate_rad_s) * euler_rate +
      e * euler_accel;

  // Earth rate: w_b_0_b = w_b_n_b + C_b_n w_n_0_n; d/dt(C_b_n w) = -w_b_n_b x (C_b_n w).
  const Vector3d w_n_0_b = s.C_n_b.transpose() * w_n_0_n_rad_s_;
  s.w_b_0_b_rad_s = s.w_b_n_b_rad_s + w_n_0_b;
  s.alpha_b_0_b_rad_s2 = s.alpha_b_n_b_rad_s2 - s.w_b_n_b_rad_s.cross(w_n_0_b);

  // Revolving base, eqs. (2.a), (2.b).
  const Matrix3d C_b_t = est::R3(s.psi_t.angle_rad);
  const Matrix3d C_t_b = C_b_t.transpose();
  s.C_n_t = s.C_n_b * C_b_t;
  const Vector3d w_b_0_t = C_t_b * s.w_b_0_b_rad_s;
  s.w_t_0_t_rad_s = w_b_0_t;
  s.w_t_0_t_rad_s.z() += s.psi_t.rate_rad_s;
  s.alpha_t_0_t_rad_s2 =
      C_t_b * s.alpha_b_0_b_rad_s2 - s.psi_t.rate_rad_s * Vector3d::UnitZ().cross(w_b_0_t);
  s.alpha_t_0_t_rad_s2.z() += s.psi_t.accel_rad_s2;

  // Linear acceleration of the body reference point and of point t.
  s.a_b_0_b_m_s2 = profile_.linear_accel_b_m_s2;
  for (const AccelSineTerm& term : profile_.linear_accel_terms) {
    s.a_b_0_b_m_s2 += term.amplitude_m_s2 * std::sin(term.omega_rad_s * t_s + term.phase_rad);
  }
  const Vector3d& r = profile_.r_t_b_b_m;
  const Vector3d& w = s.w_b_0_b_rad_s;
  const Vector3d a_t_0_b = s.a_b_0_b_m_s2 + s.alpha_b_0_b_rad_s2.cross(r) + w.cross(w.cross(r));
  s.a_t_0_t_m_s2 = C_t_b * a_t_0_b;
  return s;
}

sim::plant::BaseMotion base_motion(const MotionSample& s) {
  sim::plant::BaseMotion b;
  b.C_n_t = s.C_n_t;
  b.w_t_0_t_rad_s = s.w_t_0_t_rad_s;
  b.alpha_t_0_t_rad_s2 = s.alpha_t_0_t_rad_s2;
  b.a_t_0_t_m_s2 = s.a_t_0_t_m_s2;
  return b;
}

}  // namespace gimbal::sim
