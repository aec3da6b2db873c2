#include "gimbal/scenario/motion_track.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "gimbal/estimator/units.hpp"

namespace gimbal::sim {

namespace {

std::string at(std::size_t i, double t_s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "sample %zu (t = %.6f s)", i, t_s);
  return buf;
}

// Weighted least-squares quadratic over L equally spaced points, evaluated at point o of the
// window: row 0 gives the value, row 1 the slope (per grid step), as weights on the L points.
// The weights are a Hann taper of the distance from o, cos^2(pi d / (2 (D + 1))) with D the
// farthest point: the symmetric Hann in the interior, a one-sided taper at the ends (as LOESS
// does). Against uniform weights (the classic Savitzky-Golay) the taper all but removes the
// stopband side lobes that let the quantization noise through to rate and accel.
Eigen::Matrix<double, 2, Eigen::Dynamic> quadratic_weights(int L, int o) {
  const int D = std::max(o, L - 1 - o);
  Eigen::MatrixXd A(L, 3);
  Eigen::VectorXd w(L);
  for (int j = 0; j < L; ++j) {
    const double u = j - o;
    const double c = std::cos(std::numbers::pi * std::abs(u) / (2.0 * (D + 1)));
    w(j) = c * c;
    A(j, 0) = 1.0;
    A(j, 1) = u;
    A(j, 2) = u * u;
  }
  const Eigen::MatrixXd AtW = A.transpose() * w.asDiagonal();
  const Eigen::MatrixXd pinv = (AtW * A).ldlt().solve(AtW);
  return pinv.topRows(2);
}

struct Smoothed {
  std::vector<double> y;
  double slope_begin = 0.0;  ///< per second
  double slope_end = 0.0;
};

// Zero-phase quadratic Savitzky-Golay smoothing of a uniform series, half width M (0: none);
// the first and last M points take the edge window's fit at their offset. The end slopes come
// from the edge fits (at least 3 points).
Smoothed smooth(const std::vector<double>& x, int M, double h_s) {
  const int n = static_cast<int>(x.size());
  M = std::min(M, (n - 1) / 2);
  const int L = 2 * M + 1;
  Smoothed out;
  out.y.assign(x.size(), 0.0);
  if (M == 0) {
    out.y = x;
  }
  std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>> w;
  w.reserve(static_cast<std::size_t>(L));
  for (int o = 0; o < L && M > 0; ++o) {
    w.push_back(quadratic_weights(L, o));
  }
  for (int k = 0; k < n && M > 0; ++k) {
    const int j0 = std::clamp(k - M, 0, n - L);
    const auto& wk = w[static_cast<std::size_t>(k - j0)];
    double s = 0.0;
    for (int j = 0; j < L; ++j) {
      s += wk(0, j) * x[static_cast<std::size_t>(j0 + j)];
    }
    out.y[static_cast<std::size_t>(k)] = s;
  }
  const int Ls = std::min(std::max(L, 3), n);
  const auto wb = quadratic_weights(Ls, 0);
  const auto we = quadratic_weights(Ls, Ls - 1);
  for (int j = 0; j < Ls; ++j) {
    out.slope_begin += wb(1, j) * x[static_cast<std::size_t>(j)];
    out.slope_end += we(1, j) * x[static_cast<std::size_t>(n - Ls + j)];
  }
  out.slope_begin /= h_s;
  out.slope_end /= h_s;
  return out;
}

// Second derivatives of the clamped cubic spline through y (uniform step h, end slopes d0, dn):
// the tridiagonal system solved by the Thomas algorithm.
std::vector<double> spline_moments(const std::vector<double>& y, double h, double d0, double dn) {
  const std::size_t n = y.size();
  std::vector<double> diag(n), upper(n), rhs(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0) {
      diag[i] = 2.0;
      upper[i] = 1.0;
      rhs[i] = 6.0 / h * ((y[1] - y[0]) / h - d0);
    } else if (i == n - 1) {
      diag[i] = 2.0;
      upper[i] = 0.0;
      rhs[i] = 6.0 / h * (dn - (y[n - 1] - y[n - 2]) / h);
    } else {
      diag[i] = 4.0;
      upper[i] = 1.0;
      rhs[i] = 6.0 / (h * h) * (y[i + 1] - 2.0 * y[i] + y[i - 1]);
    }
  }
  // Every sub-diagonal coefficient is 1.
  for (std::size_t i = 1; i < n; ++i) {
    const double f = 1.0 / diag[i - 1];
    diag[i] -= f * upper[i - 1];
    rhs[i] -= f * rhs[i - 1];
  }
  std::vector<double> m(n);
  m[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) {
    m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
  }
  return m;
}

// Half width of a window in grid steps (capped far above any recording's length: the sample
// count check then refuses it).
int half_width(double window_s, double period_s) {
  return static_cast<int>(std::lround(std::min(window_s / (2.0 * period_s), 1e8)));
}

}  // namespace

std::expected<MotionTrack, std::string> MotionTrack::build(std::span<const TrackSample> samples,
                                                           const TrackOptions& options) {
  using R = std::expected<MotionTrack, std::string>;
  if (!(std::isfinite(options.smoothing_window_s) && options.smoothing_window_s >= 0.0) ||
      !(std::isfinite(options.psi_t_smoothing_window_s) &&
        options.psi_t_smoothing_window_s >= 0.0) ||
      !(std::isfinite(options.max_gap_s) && options.max_gap_s > 0.0)) {
    return R(std::unexpect,
             "motion track: the smoothing windows must be finite and >= 0 s, max_gap_s finite "
             "and > 0 s");
  }
  const std::size_t n = samples.size();
  if (n < 4) {
    return R(std::unexpect, "motion track: " + std::to_string(n) +
                                " samples; at least 4 (and three smoothing windows) are needed");
  }
  const bool with_psi_t = samples[0].psi_t_rad.has_value();
  for (std::size_t i = 0; i < n; ++i) {
    const TrackSample& s = samples[i];
    if (!std::isfinite(s.t_s)) {
      return R(std::unexpect, "motion track: sample " + std::to_string(i) + ": time not finite");
    }
    if (!std::isfinite(s.roll_rad) || !std::isfinite(s.pitch_rad) ||
        !std::isfinite(s.heading_rad) || (s.psi_t_rad && !std::isfinite(*s.psi_t_rad))) {
      return R(std::unexpect, "motion track: " + at(i, s.t_s) + ": an angle is not finite");
    }
    if (s.psi_t_rad.has_value() != with_psi_t) {
      return R(std::unexpect, "motion track: " + at(i, s.t_s) +
                                  (with_psi_t ? ": psi_t missing (sample 0 has it)"
                                              : ": psi_t given (sample 0 has none)"));
    }
    if (!(std::abs(s.pitch_rad) < 0.5 * std::numbers::pi)) {
      return R(std::unexpect, "motion track: " + at(i, s.t_s) +
                                  ": |pitch| >= 90 deg (the Euler angles are singular there)");
    }
    if (i > 0) {
      const double dt = s.t_s - samples[i - 1].t_s;
      if (!(dt > 0.0)) {
        return R(std::unexpect,
                 "motion track: " + at(i, s.t_s) + ": time not after the previous sample's");
      }
      if (dt > options.max_gap_s) {
        char buf[96];
        std::snprintf(buf, sizeof buf, ": gap of %.6f s after the previous sample (max %.6f s)", dt,
                      options.max_gap_s);
        return R(std::unexpect, "motion track: " + at(i, s.t_s) + buf);
      }
    }
  }

  // Median period, grid and window sizes.
  std::vector<double> periods(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    periods[i - 1] = samples[i].t_s - samples[i - 1].t_s;
  }
  const std::size_t mid = periods.size() / 2;
  std::nth_element(periods.begin(), periods.begin() + static_cast<std::ptrdiff_t>(mid),
                   periods.end());
  const double period = periods[mid];
  const int M = half_width(options.smoothing_window_s, period);
  const int Mp = with_psi_t ? half_width(options.psi_t_smoothing_window_s, period) : 0;
  const std::size_t needed =
      std::max<std::size_t>(4, 3 * static_cast<std::size_t>(2 * std::max(M, Mp) + 1));
  if (n < needed) {
    return R(std::unexpect, "motion track: " + std::to_string(n) + " samples; " +
                                std::to_string(needed) +
                                " are needed (three smoothing windows at the median period)");
  }
  MotionTrack track;
  track.t0_s_ = samples[0].t_s;
  const double span_s = samples[n - 1].t_s - samples[0].t_s;
  track.intervals_ =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(span_s / period)));
  track.h_s_ = span_s / static_cast<double>(track.intervals_);
  const std::size_t nodes = track.intervals_ + 1;

  // Unwrap, resample, smooth, spline: one axis at a time.
  std::vector<double> raw(n);
  std::vector<double> grid(nodes);
  const auto make_axis = [&](auto get, int half) {
    raw[0] = get(samples[0]);
    for (std::size_t i = 1; i < n; ++i) {
      raw[i] = raw[i - 1] + est::wrap_pi(get(samples[i]) - get(samples[i - 1]));
    }
    std::size_t j = 0;
    for (std::size_t k = 0; k < nodes; ++k) {
      const double t =
          k + 1 == nodes ? samples[n - 1].t_s : track.t0_s_ + track.h_s_ * static_cast<double>(k);
      while (j + 2 < n && samples[j + 1].t_s <= t) {
        ++j;
      }
      const double f =
          std::clamp((t - samples[j].t_s) / (samples[j + 1].t_s - samples[j].t_s), 0.0, 1.0);
      grid[k] = raw[j] + f * (raw[j + 1] - raw[j]);
    }
    Smoothed sm = smooth(grid, half, track.h_s_);
    Spline s;
    s.m = spline_moments(sm.y, track.h_s_, sm.slope_begin, sm.slope_end);
    s.y = std::move(sm.y);
    return s;
  };
  track.roll_ = make_axis([](const TrackSample& s) { return s.roll_rad; }, M);
  std::vector<double> raw_roll = raw;
  track.pitch_ = make_axis([](const TrackSample& s) { return s.pitch_rad; }, M);
  std::vector<double> raw_pitch = raw;
  track.yaw_ = make_axis([](const TrackSample& s) { return s.heading_rad; }, M);
  std::vector<double> raw_yaw = raw;

  // Residuals at the recorded times.
  const auto rms = [&](const std::vector<double>& rec, const Spline& s) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = rec[i] - track.eval(s, samples[i].t_s).angle_rad;
      sum += e * e;
    }
    return std::sqrt(sum / static_cast<double>(n));
  };
  track.fit_.period_s = period;
  track.fit_.samples = n;
  track.fit_.window_points = static_cast<std::size_t>(2 * M + 1);
  track.fit_.residual_rms_roll_rad = rms(raw_roll, track.roll_);
  track.fit_.residual_rms_pitch_rad = rms(raw_pitch, track.pitch_);
  track.fit_.residual_rms_heading_rad = rms(raw_yaw, track.yaw_);
  if (with_psi_t) {
    track.psi_t_ = make_axis([](const TrackSample& s) { return *s.psi_t_rad; }, Mp);
    track.fit_.residual_rms_psi_t_rad = rms(raw, track.psi_t_);
  }
  return track;
}

AngleState MotionTrack::psi_t(double t_s) const {
  return has_psi_t() ? eval(psi_t_, t_s) : AngleState{};
}

AngleState MotionTrack::eval(const Spline& s, double t_s) const {
  // NaN goes to the first branch too (held start).
  if (!(t_s > t0_s_)) {
    return AngleState{s.y.front(), 0.0, 0.0};
  }
  if (t_s >= end_s()) {
    return AngleState{s.y.back(), 0.0, 0.0};
  }
  const double x = (t_s - t0_s_) / h_s_;
  const std::size_t k = std::min(static_cast<std::size_t>(x), intervals_ - 1);
  const double b = x - static_cast<double>(k);
  const double a = 1.0 - b;
  const double y0 = s.y[k];
  const double y1 = s.y[k + 1];
  const double m0 = s.m[k];
  const double m1 = s.m[k + 1];
  const double h = h_s_;
  AngleState out;
  out.angle_rad = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
  out.rate_rad_s = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
  out.accel_rad_s2 = a * m0 + b * m1;
  return out;
}

}  // namespace gimbal::sim
