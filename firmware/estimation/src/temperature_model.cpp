#include "gimbal/firmware/estimation/temperature_model.hpp"

#include <cmath>

namespace gimbal::fw {

void TemperatureModel::add(double temperature_c, const Eigen::Vector2d& bias_rad_s) {
  if (!std::isfinite(temperature_c) || !bias_rad_s.allFinite()) {
    return;
  }
  const double at = (temperature_c - kMinTemperatureC) / kBinWidthK;
  if (!(at >= 0.0) || !(at < static_cast<double>(kBins))) {
    return;
  }
  TemperatureBin& b = bins_[static_cast<std::size_t>(at)];
  if (b.count < kMaxBinCount) {
    ++b.count;
  }
  const double w = 1.0 / static_cast<double>(b.count);
  b.bias_y_rad_s += w * (bias_rad_s.x() - b.bias_y_rad_s);
  b.bias_z_rad_s += w * (bias_rad_s.y() - b.bias_z_rad_s);
  ++observations_;
}

const TemperatureFit& TemperatureModel::fit(double min_span_k) {
  fit_ = TemperatureFit{};
  double sw = 0.0;
  double st = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  for (std::size_t i = 0; i < kBins; ++i) {
    if (bins_[i].count == 0) {
      continue;
    }
    const double t = kMinTemperatureC + (static_cast<double>(i) + 0.5) * kBinWidthK;
    const double w = static_cast<double>(bins_[i].count);
    lo = fit_.bins_used == 0 ? t : lo;
    hi = t;
    sw += w;
    st += w * t;
    ++fit_.bins_used;
  }
  if (fit_.bins_used < 2) {
    return fit_;
  }
  fit_.min_c = lo;
  fit_.max_c = hi;
  fit_.span_k = hi - lo;
  fit_.center_c = st / sw;
  double stt = 0.0;
  Eigen::Vector2d sb = Eigen::Vector2d::Zero();
  Eigen::Vector2d stb = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < kBins; ++i) {
    if (bins_[i].count == 0) {
      continue;
    }
    const double dt =
        kMinTemperatureC + (static_cast<double>(i) + 0.5) * kBinWidthK - fit_.center_c;
    const double w = static_cast<double>(bins_[i].count);
    const Eigen::Vector2d b(bins_[i].bias_y_rad_s, bins_[i].bias_z_rad_s);
    stt += w * dt * dt;
    sb += w * b;
    stb += w * dt * b;
  }
  fit_.offset_rad_s = sb / sw;
  fit_.slope_rad_s_per_k = stb / stt;
  fit_.active = fit_.span_k >= min_span_k && stt > 0.0 && fit_.offset_rad_s.allFinite() &&
                fit_.slope_rad_s_per_k.allFinite();
  return fit_;
}

Eigen::Vector2d TemperatureModel::bias_at(double temperature_c) const {
  if (!fit_.active || !std::isfinite(temperature_c)) {
    return Eigen::Vector2d::Zero();
  }
  const double t = std::fmin(std::fmax(temperature_c, fit_.min_c), fit_.max_c);
  return fit_.offset_rad_s + fit_.slope_rad_s_per_k * (t - fit_.center_c);
}

}  // namespace gimbal::fw
