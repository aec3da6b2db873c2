// Sight-line figures of a run: drift of the inertial direction of the boresight (x_m) and
// jitter (its high-passed angle), with the amplitude of chosen tones. Host-only.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace gimbal::sim::closed_loop {

/// Azimuth (about down, from x_0 towards y_0) and elevation (positive up) of a direction in an
/// NED-like inertial frame, in rad.
struct AzEl {
  double az_rad = 0.0;
  double el_rad = 0.0;
};
[[nodiscard]] AzEl az_el_of(const Eigen::Vector3d& direction_0);

/// Drift of the sight line against its direction at the start of the run.
struct DriftSample {
  double az_rad = 0.0;     ///< azimuth change, wrapped to (-pi, pi]
  double el_rad = 0.0;     ///< elevation change
  double total_rad = 0.0;  ///< angle between the two directions
};

class DriftTracker {
 public:
  void start(const Eigen::Vector3d& los_0);
  [[nodiscard]] DriftSample sample(const Eigen::Vector3d& los_0) const;

 private:
  Eigen::Vector3d start_ = Eigen::Vector3d::UnitX();
  AzEl start_az_el_{};
};

/// The angular motion of a frame's x axis (the sight line) about the frame's own y and z axes,
/// summed step by step: each step's rotation C_0_f(k-1)^T C_0_f(k) as a rotation vector in f.
/// No angle is taken against the horizon and none is wrapped, so a sight line through the
/// zenith or turning past 180 deg moves these by what it moved (an azimuth read against the
/// horizon flips by 180 deg at the zenith). The rotation about x (roll about the sight line)
/// does not move the line and is left out. high-passed, these are the jitter about the
/// sight's elevation (y) and azimuth (z) axes, the image's own axes.
class SightLineMotion {
 public:
  /// The summed angles up to this step; the first call starts them at zero.
  [[nodiscard]] AzEl step(const Eigen::Matrix3d& C_0_f);

 private:
  Eigen::Matrix3d last_ = Eigen::Matrix3d::Identity();
  bool started_ = false;
  AzEl sum_{};
};

/// Second-order Butterworth high-pass (bilinear transform), for the jitter.
class HighPass2 {
 public:
  HighPass2(double cutoff_hz, double sample_rate_hz);
  [[nodiscard]] double step(double x);

 private:
  double b0_, b1_, b2_, a1_, a2_;
  double x1_ = 0.0, x2_ = 0.0, y1_ = 0.0, y2_ = 0.0;
};

/// Amplitude of a sinusoid of known angular frequency in a uniformly sampled signal, by
/// least squares on sin/cos: exact for a pure tone over any window; another tone of amplitude A
/// at a distance dw leaks about A / (dw T) into it over a window T (1e-4 A for the base tones
/// over a 115 s run).
class ToneAmplitude {
 public:
  explicit ToneAmplitude(double omega_rad_s) : omega_(omega_rad_s) {}
  void add(double t_s, double x);
  [[nodiscard]] double amplitude() const;

 private:
  double omega_;
  double ss_ = 0.0, cc_ = 0.0, sc_ = 0.0, xs_ = 0.0, xc_ = 0.0;
};

/// Median and 95th percentile (linear interpolation between order statistics).
[[nodiscard]] double percentile(std::vector<double> v, double p);

}  // namespace gimbal::sim::closed_loop
