#pragma once
// The attitude error a scheduler stall leaves, told to the estimator (docs/firmware/app.md,
// "Stalls").
//
// When the scheduler skips deadlines, the inner loop holds the last rates over the missed time
// tau while the gimbal goes on moving. At an angular acceleration a the hold is wrong by about
// a tau^2 / 2; the model gives the estimator (a tau^2)^2 as variance (a factor 2 of margin) with
// a the larger of
//   - the sight line's RMS acceleration over the last accel_time_constant_s: an exponential mean
//     of |delta w|^2 / T^2 over baselines of T = baseline_s (10 ms: over one 2-kHz tick the DTG's
//     sample noise alone would read as 6 rad/s^2 in the paper's scenario; over 10 ms as 0.3),
//     which starts at the worst case and so is conservative until it has seen the gimbal move,
//     and
//   - the change of the DTG rates across the stall itself over the stall's time,
// and at most accel_max_rad_s2 (the gimbal's torque limit over its inertia). The error is capped
// at max_error_rad (an attitude the next INS fusions correct either way).
//
// Portable core: no heap, no clock reads (the tick's time is given).
#include "gimbal/estimator/rotation.hpp"

namespace gimbal::fw {

struct StallErrorConfig {
  double accel_max_rad_s2 = 50.0;
  double max_error_rad = 0.02;
  double accel_time_constant_s = 0.5;
  double baseline_s = 0.01;
};

class StallErrorModel {
 public:
  explicit StallErrorModel(const StallErrorConfig& config = {});

  /// Every inner tick's rate vector (raw w_m, rad/s) and the time the tick stood for.
  void observe(const est::Vec3& w_rad_s, double dt_s);
  /// The attitude variance (rad^2) of a stall of tau_s missed seconds, read on the tick after it:
  /// its DTG rates q, r against the last observed ones over span_s (the time since that tick).
  [[nodiscard]] double variance_rad2(double tau_s, double span_s, double q_rad_s,
                                     double r_rad_s) const;
  /// The RMS acceleration the model uses now (rad/s^2).
  [[nodiscard]] double accel_rms_rad_s2() const;
  /// Back to the worst case: the next stall before the gimbal was seen to move is conservative.
  void reset();

 private:
  StallErrorConfig config_;
  double mean_sq_accel_ = 0.0;
  est::Vec3 last_w_rad_s_ = est::Vec3::Zero();
  est::Vec3 reference_w_rad_s_ = est::Vec3::Zero();  ///< the rates at the baseline's start
  double since_reference_s_ = 0.0;
  bool have_last_ = false;
  bool have_reference_ = false;
};

}  // namespace gimbal::fw
