// The DTG's bias against its temperature (issue 16, deliverable 5; docs/estimator.md,
// "Temperature"): learnt by the firmware from its own converged estimates across runs, kept in
// the bias store (bias_record.hpp), applied to the DTG rates as a feed-forward so that the EKF
// tracks only the residual.
//
// Learning: add(T, b) with the DTG's total bias b = [y, z] (the EKF's residual plus the
// feed-forward it ran with) at the DTG temperature T, while the filter has converged. Each
// observation goes into its temperature bin (kBins of kBinWidthK from kMinTemperatureC): a
// running mean whose weight stops at kMaxBinCount, after which it is an exponential mean, so
// that a DTG that ages is followed.
//
// The model (fit()): per axis, the least-squares line b = a + k (T - T_c) through the bins,
// each weighted by its count, once the bins with data span at least min_span_k; before that
// it is inactive and bias_at() is 0. Outside the bins' span the line is not extrapolated: b is
// held at the span's ends. fit() runs at start-up only (Firmware::start), so that the
// feed-forward never moves under a running filter; what a run learns is used at the next start.
// Portable, pure, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "gimbal/estimator/rotation.hpp"

namespace gimbal::fw {

struct TemperatureBin {
  std::uint32_t count = 0;
  double bias_y_rad_s = 0.0;
  double bias_z_rad_s = 0.0;
  bool operator==(const TemperatureBin&) const = default;
};

/// The fitted line of one fit(): b(T) = offset + slope (T - center_c), per DTG axis [y, z].
struct TemperatureFit {
  bool active = false;
  double center_c = 0.0;
  Eigen::Vector2d offset_rad_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d slope_rad_s_per_k = Eigen::Vector2d::Zero();
  double min_c = 0.0;  ///< the coldest bin with data (its centre): below it, b(min_c)
  double max_c = 0.0;  ///< the warmest: above it, b(max_c)
  double span_k = 0.0;
  std::uint32_t bins_used = 0;
};

class TemperatureModel {
 public:
  static constexpr std::size_t kBins = 64;
  static constexpr double kMinTemperatureC = -40.0;
  static constexpr double kBinWidthK = 2.0;  ///< -40 .. 88 degC
  static constexpr std::uint32_t kMaxBinCount = 600;
  using Bins = std::array<TemperatureBin, kBins>;

  /// One observation; ignored when T is outside the bins or anything is not finite.
  void add(double temperature_c, const Eigen::Vector2d& bias_rad_s);
  /// The line through the bins (active when they span at least min_span_k kelvin).
  const TemperatureFit& fit(double min_span_k);
  [[nodiscard]] const TemperatureFit& current_fit() const { return fit_; }
  /// The feed-forward at T: the fitted line, or 0 while inactive.
  [[nodiscard]] Eigen::Vector2d bias_at(double temperature_c) const;

  [[nodiscard]] const Bins& bins() const { return bins_; }
  /// The bins a store gave (bias_record.hpp checked them); the fit is not redone.
  void set_bins(const Bins& bins) { bins_ = bins; }
  void clear() {
    bins_ = Bins{};
    fit_ = TemperatureFit{};
  }
  [[nodiscard]] std::uint64_t observations() const { return observations_; }

 private:
  Bins bins_{};
  TemperatureFit fit_{};
  std::uint64_t observations_ = 0;
};

}  // namespace gimbal::fw
