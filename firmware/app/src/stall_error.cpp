#include "gimbal/firmware/app/stall_error.hpp"

#include <algorithm>
#include <cmath>

namespace gimbal::fw {

StallErrorModel::StallErrorModel(const StallErrorConfig& config) : config_(config) { reset(); }

void StallErrorModel::reset() {
  mean_sq_accel_ = config_.accel_max_rad_s2 * config_.accel_max_rad_s2;
  have_last_ = false;
  have_reference_ = false;
  since_reference_s_ = 0.0;
}

void StallErrorModel::observe(const est::Vec3& w_rad_s, double dt_s) {
  if (!w_rad_s.allFinite() || !(dt_s > 0.0)) {
    return;  // a bad tick teaches nothing; the last good rates stay the reference
  }
  last_w_rad_s_ = w_rad_s;
  have_last_ = true;
  if (!have_reference_) {
    reference_w_rad_s_ = w_rad_s;
    have_reference_ = true;
    since_reference_s_ = 0.0;
    return;
  }
  since_reference_s_ += dt_s;
  if (since_reference_s_ < config_.baseline_s) {
    return;
  }
  // The rate change over the baseline: the gimbal's motion, with the DTG's sample noise divided
  // by the baseline instead of by one tick.
  const double a_sq =
      (w_rad_s - reference_w_rad_s_).squaredNorm() / (since_reference_s_ * since_reference_s_);
  const double a_max_sq = config_.accel_max_rad_s2 * config_.accel_max_rad_s2;
  const double alpha = since_reference_s_ / (config_.accel_time_constant_s + since_reference_s_);
  mean_sq_accel_ += alpha * (std::min(a_sq, a_max_sq) - mean_sq_accel_);
  reference_w_rad_s_ = w_rad_s;
  since_reference_s_ = 0.0;
}

double StallErrorModel::accel_rms_rad_s2() const { return std::sqrt(mean_sq_accel_); }

double StallErrorModel::variance_rad2(double tau_s, double span_s, double q_rad_s,
                                      double r_rad_s) const {
  if (!(tau_s > 0.0)) {
    return 0.0;
  }
  double gap = config_.accel_max_rad_s2;  // nothing to compare with: the worst case
  if (have_last_ && span_s > 0.0) {
    gap = std::hypot(q_rad_s - last_w_rad_s_.y(), r_rad_s - last_w_rad_s_.z()) / span_s;
    gap = std::isfinite(gap) ? gap : config_.accel_max_rad_s2;
  }
  const double a = std::min(std::max(accel_rms_rad_s2(), gap), config_.accel_max_rad_s2);
  const double err_rad = std::min(a * tau_s * tau_s, config_.max_error_rad);
  return err_rad * err_rad;
}

}  // namespace gimbal::fw
