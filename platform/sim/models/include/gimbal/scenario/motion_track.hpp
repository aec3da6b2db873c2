// Recorded vehicle motion (INS Euler angles of a real drive, and optionally the base encoder)
// turned into a smooth, self-consistent motion that sim::VehicleMotion can play back in place
// of the analytic sinusoids (docs/config.md, "Recorded motion").
//
// Method (build):
//   1. Unwrap every angle (steps above pi become continuous; heading in [0, 2pi) or (-pi, pi]).
//   2. Resample linearly onto a uniform grid spanning [first, last sample time] whose period is
//      the median sample period (for a capture without timing jitter this is the identity).
//   3. Smooth each angle with a zero-phase local quadratic fit over the window, weighted by a
//      Hann taper of the distance (a weighted Savitzky-Golay filter; the first and last half
//      windows take a one-sided fit evaluated at their offset). The taper is the reason for
//      the choice: the uniform-weight Savitzky-Golay filter of the same bandwidth lets through
//      side lobes of the quantization noise, 15 deg/s^2 RMS of acceleration noise at 200 Hz
//      against 1.0 deg/s^2.
//   4. Interpolate the smoothed grid with a C2 cubic spline whose end slopes are those of the
//      edge fits. Angle, rate and acceleration are the spline and its exact derivatives, so the
//      three agree by construction (rate is d/dt angle, accel d/dt rate, everywhere): the plant's
//      C_n_t, w_t_0_t, alpha_t_0_t and so the simulated gyro agree with the truth attitude.
//      Separate Savitzky-Golay derivative filters (with a quintic Hermite between the nodes)
//      would not: their frequency response differs from the smoother's (0.30 against 0.76 at
//      60 rad/s for a 0.1 s uniform window), so the nodes would disagree with one another.
//
// Frequency response of the smoothing at 200 Hz (docs/config.md, "Recorded motion"): the
// default 0.15 s attitude window passes the vehicle's motion (below 10 rad/s) with unit gain,
// is -3 dB at 58 rad/s and passes 0.03 at 101 rad/s: the paper's structural component is not
// reproduced in roll, pitch and heading (at 0.0055 deg quantization it is under two counts
// anyway). psi_t has its own, shorter window (default 0.04 s: 0.995 at 60 rad/s, 0.96 at
// 101 rad/s, -3 dB at 184 rad/s), so the turret oscillation comes through.
//
// Outside [begin_s, end_s] the track holds the end attitude with zero rate and acceleration
// (the rate steps there: run the simulation inside the span).
//
// Evaluating (roll, pitch, yaw, psi_t) does not allocate and costs O(1) (uniform grid).
#pragma once

#include <cstddef>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gimbal/scenario/motion.hpp"

namespace gimbal::sim {

/// One INS message: its validity time and Euler angles, C_n_b = R3(heading) R2(pitch) R1(roll).
struct TrackSample {
  double t_s = 0.0;  ///< scenario time, strictly increasing across samples
  double roll_rad = 0.0;
  double pitch_rad = 0.0;    ///< |pitch| < 90 deg
  double heading_rad = 0.0;  ///< any branch ([0, 2pi), (-pi, pi]): it is unwrapped
  /// Revolving base w.r.t. body (the base encoder) when known; either every sample has it or
  /// none does.
  std::optional<double> psi_t_rad;
};

struct TrackOptions {
  /// Zero-phase smoothing of roll, pitch and heading (INS angles are quantized, 0.0055 deg):
  /// the span of the Hann-weighted fit (0.15 s has the bandwidth of a 0.1 s uniform
  /// Savitzky-Golay window); 0 = none (the spline goes through the resampled recording). >= 0.
  double smoothing_window_s = 0.15;
  /// The same for psi_t, whose turret oscillation (9.5 Hz in the paper) the attitude window
  /// would cut by a third. >= 0.
  double psi_t_smoothing_window_s = 0.04;
  /// A longer gap between two samples is refused (named with its time). > 0.
  double max_gap_s = 0.5;
};

/// What the build found.
struct TrackFit {
  double period_s = 0.0;          ///< median sample period = the grid's period (to rounding)
  std::size_t samples = 0;        ///< recorded samples
  std::size_t window_points = 0;  ///< points of the attitude smoothing window (odd)
  /// RMS over the recorded samples of (recorded - track) angle, per axis; psi_t 0 if absent.
  double residual_rms_roll_rad = 0.0;
  double residual_rms_pitch_rad = 0.0;
  double residual_rms_heading_rad = 0.0;
  double residual_rms_psi_t_rad = 0.0;
};

class MotionTrack {
 public:
  /// Refuses, with a message naming the sample index and time: fewer samples than three
  /// smoothing windows (and at least 4), a non-finite value, times not strictly increasing, a
  /// gap longer than max_gap_s, |pitch| >= 90 deg, psi_t on some samples only; and options out
  /// of range.
  [[nodiscard]] static std::expected<MotionTrack, std::string> build(
      std::span<const TrackSample> samples, const TrackOptions& options = {});

  /// Euler angles of C_n_b (heading unwrapped, so it may leave [0, 2pi)) and derivatives.
  [[nodiscard]] AngleState roll(double t_s) const { return eval(roll_, t_s); }
  [[nodiscard]] AngleState pitch(double t_s) const { return eval(pitch_, t_s); }
  [[nodiscard]] AngleState yaw(double t_s) const { return eval(yaw_, t_s); }
  [[nodiscard]] bool has_psi_t() const { return !psi_t_.y.empty(); }
  /// Zero angle, rate and accel when !has_psi_t().
  [[nodiscard]] AngleState psi_t(double t_s) const;

  [[nodiscard]] double begin_s() const { return t0_s_; }
  [[nodiscard]] double end_s() const { return t0_s_ + h_s_ * static_cast<double>(intervals_); }
  [[nodiscard]] std::size_t samples() const { return fit_.samples; }
  [[nodiscard]] const TrackFit& fit() const { return fit_; }

 private:
  // Cubic spline on the grid: values y and second derivatives m at the nodes.
  struct Spline {
    std::vector<double> y;
    std::vector<double> m;
  };
  MotionTrack() = default;
  [[nodiscard]] AngleState eval(const Spline& s, double t_s) const;

  double t0_s_ = 0.0;
  double h_s_ = 0.0;
  std::size_t intervals_ = 0;
  Spline roll_;
  Spline pitch_;
  Spline yaw_;
  Spline psi_t_;
  TrackFit fit_;
};

}  // namespace gimbal::sim
