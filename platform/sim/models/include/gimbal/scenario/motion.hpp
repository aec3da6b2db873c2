// Vehicle and revolving-base motion of the scenario (paper Section 6), evaluated analytically.
//
// Each of the four angles (vehicle roll phi, pitch theta, yaw psi, and the revolving base
// azimuth psi_t with respect to the body) is an offset plus a list of sinusoids
// A sin(w t + p); the structural component Delta, another list, is added on all four. The
// vehicle's linear acceleration is a constant body-frame vector plus body-frame sinusoids.
// Derivatives are analytic, so rates and accelerations are exact at any time. A recorded
// track (motion_track.hpp) can take the place of the Euler angles (and of psi_t).
//
// Frames (estimator/frames.hpp): n is NED and rotates with respect to inertial space 0 at the
// earth rate (optional; transport rate zero); C_n_b = R3(psi) R2(theta) R1(phi);
// C_b_t = R3(psi_t). The true inertial attitude of n is C_0_n(t) = exp_so3(t w_n_0_n), with
// C_0_n(0) = I.
//
// Evaluating a sample does not allocate.
#pragma once

#include <Eigen/Dense>
#include <expected>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gimbal/plant/gimbal_dynamics.hpp"

namespace gimbal::sim {

/// A sin(omega t + phase).
struct SineTerm {
  double amplitude_rad = 0.0;
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;
  bool operator==(const SineTerm&) const = default;
};

/// offset + sum of sinusoids.
struct AngleProfile {
  double offset_rad = 0.0;
  std::vector<SineTerm> terms;
  bool operator==(const AngleProfile&) const = default;
};

/// amplitude (a body-frame vector) * sin(omega t + phase).
struct AccelSineTerm {
  Eigen::Vector3d amplitude_m_s2 = Eigen::Vector3d::Zero();
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;
  bool operator==(const AccelSineTerm&) const = default;
};

struct MotionProfile {
  AngleProfile roll;                 ///< phi of C_n_b
  AngleProfile pitch;                ///< theta of C_n_b; its peak must stay below 90 deg
  AngleProfile yaw;                  ///< psi of C_n_b
  AngleProfile psi_t;                ///< revolving base w.r.t. body, about z_b
  std::vector<SineTerm> structural;  ///< Delta, added on roll, pitch, yaw and psi_t
  /// Inertial acceleration of the body reference point, in b, gravity excluded (gravity is
  /// the plumb-bob g of the plant, which holds the earth's centripetal term).
  Eigen::Vector3d linear_accel_b_m_s2 = Eigen::Vector3d::Zero();
  std::vector<AccelSineTerm> linear_accel_terms;
  /// Point t (origin of the revolving base frame) from the body reference point, in b.
  Eigen::Vector3d r_t_b_b_m = Eigen::Vector3d(0.0, 0.0, -0.5);
  bool operator==(const MotionProfile&) const = default;
};

/// The paper's profile (Section 6).
[[nodiscard]] MotionProfile paper_motion();
/// Names accepted by motion_preset(): "paper", "static" (no motion at all: only the earth
/// rate moves the vehicle with respect to inertial space), "rough" (about three times the
/// paper's amplitudes, extra 1-2 rad/s terms, a larger turret oscillation and structural
/// component, and a vertical-dominant linear vibration).
[[nodiscard]] std::span<const std::string_view> motion_preset_names();
[[nodiscard]] std::expected<MotionProfile, std::string> motion_preset(std::string_view name);

/// An angle and its first two time derivatives.
struct AngleState {
  double angle_rad = 0.0;
  double rate_rad_s = 0.0;
  double accel_rad_s2 = 0.0;
};

/// Sum of sinusoids and its analytic derivatives at t.
[[nodiscard]] AngleState evaluate_terms(std::span<const SineTerm> terms, double t_s);
/// offset + terms (without the structural component).
[[nodiscard]] AngleState evaluate_angle(const AngleProfile& profile, double t_s);

/// Everything about the vehicle and the revolving base at one instant.
struct MotionSample {
  double t_s = 0.0;
  AngleState roll;  ///< structural component included
  AngleState pitch;
  AngleState yaw;
  AngleState psi_t;
  Eigen::Matrix3d C_n_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_b_n_b_rad_s = Eigen::Vector3d::Zero();       ///< E(phi, theta) euler_dot
  Eigen::Vector3d alpha_b_n_b_rad_s2 = Eigen::Vector3d::Zero();  ///< its time derivative, in b
  Eigen::Vector3d w_b_0_b_rad_s = Eigen::Vector3d::Zero();       ///< what the INS rate channels see
  Eigen::Vector3d alpha_b_0_b_rad_s2 = Eigen::Vector3d::Zero();  ///< eq. (1.b)
  Eigen::Matrix3d C_n_t = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_t_0_t_rad_s = Eigen::Vector3d::Zero();       ///< eq. (2.a)
  Eigen::Vector3d alpha_t_0_t_rad_s2 = Eigen::Vector3d::Zero();  ///< eq. (2.b)
  Eigen::Vector3d a_b_0_b_m_s2 = Eigen::Vector3d::Zero();        ///< body reference point, in b
  /// Inertial acceleration of point t, in t, gravity excluded: C_t_b (a_b + alpha x r +
  /// w x (w x r)) with r = r_t_b_b and the inertial w_b_0_b, alpha_b_0_b.
  Eigen::Vector3d a_t_0_t_m_s2 = Eigen::Vector3d::Zero();
};

/// The plant's input: C_n_t, w_t_0_t, alpha_t_0_t, a_t_0_t.
[[nodiscard]] sim::plant::BaseMotion base_motion(const MotionSample& s);

class MotionTrack;  // motion_track.hpp

class VehicleMotion {
 public:
  /// earth_rate_enabled: frame n turns with respect to inertial space at
  /// est::earth_rate_n(latitude_rad); otherwise n is inertial.
  VehicleMotion(MotionProfile profile, bool earth_rate_enabled, double latitude_rad);
  /// With a recorded track (may be null: then as above): roll, pitch and yaw come from the
  /// track, without the structural component (a recording holds its own); psi_t from the track
  /// when it has one, else from the profile with the structural component. The linear
  /// acceleration and r_t_b_b stay the profile's.
  VehicleMotion(MotionProfile profile, std::shared_ptr<const MotionTrack> track,
                bool earth_rate_enabled, double latitude_rad);

  [[nodiscard]] MotionSample sample(double t_s) const;
  /// True inertial attitude of the navigation frame: exp_so3(t w_n_0_n); I at t = 0.
  [[nodiscard]] Eigen::Matrix3d C_0_n(double t_s) const;
  /// Inertial rate of n in n: the earth rate, or zero.
  [[nodiscard]] const Eigen::Vector3d& w_n_0_n_rad_s() const { return w_n_0_n_rad_s_; }
  [[nodiscard]] const MotionProfile& profile() const { return profile_; }
  [[nodiscard]] const std::shared_ptr<const MotionTrack>& track() const { return track_; }

 private:
  MotionProfile profile_;
  std::shared_ptr<const MotionTrack> track_;
  Eigen::Vector3d w_n_0_n_rad_s_ = Eigen::Vector3d::Zero();
};

}  // namespace gimbal::sim
