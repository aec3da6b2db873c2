#include "gimbal/closed_loop/los_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"

namespace gimbal::sim::closed_loop {

AzEl az_el_of(const Eigen::Vector3d& d) {
  return {std::atan2(d.y(), d.x()), std::atan2(-d.z(), std::hypot(d.x(), d.y()))};
}

void DriftTracker::start(const Eigen::Vector3d& los_0) {
  start_ = los_0.normalized();
  start_az_el_ = az_el_of(start_);
}

DriftSample DriftTracker::sample(const Eigen::Vector3d& los_0) const {
  const Eigen::Vector3d d = los_0.normalized();
  const AzEl ae = az_el_of(d);
  DriftSample s;
  s.az_rad = est::wrap_pi(ae.az_rad - start_az_el_.az_rad);
  s.el_rad = ae.el_rad - start_az_el_.el_rad;
  s.total_rad = std::atan2(start_.cross(d).norm(), start_.dot(d));
  return s;
}

AzEl SightLineMotion::step(const Eigen::Matrix3d& C_0_f) {
  if (started_) {
    const Eigen::Vector3d turn = est::log_so3(last_.transpose() * C_0_f);
    sum_.az_rad += turn.z();
    sum_.el_rad += turn.y();
  }
  last_ = C_0_f;
  started_ = true;
  return sum_;
}

HighPass2::HighPass2(double cutoff_hz, double sample_rate_hz) {
  // Bilinear transform of s^2 / (s^2 + sqrt(2) wc s + wc^2) with pre-warping.
  const double k = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  const double q = std::numbers::sqrt2;
  const double norm = 1.0 / (1.0 + q * k + k * k);
  b0_ = norm;
  b1_ = -2.0 * norm;
  b2_ = norm;
  a1_ = 2.0 * (k * k - 1.0) * norm;
  a2_ = (1.0 - q * k + k * k) * norm;
}

double HighPass2::step(double x) {
  const double y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

void ToneAmplitude::add(double t_s, double x) {
  const double s = std::sin(omega_ * t_s);
  const double c = std::cos(omega_ * t_s);
  ss_ += s * s;
  cc_ += c * c;
  sc_ += s * c;
  xs_ += x * s;
  xc_ += x * c;
}

double ToneAmplitude::amplitude() const {
  const double det = ss_ * cc_ - sc_ * sc_;
  if (!(det > 0.0)) {
    return 0.0;
  }
  const double a = (xs_ * cc_ - xc_ * sc_) / det;
  const double b = (xc_ * ss_ - xs_ * sc_) / det;
  return std::hypot(a, b);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return v[lo] * (1.0 - f) + v[hi] * f;
}

}  // namespace gimbal::sim::closed_loop
