// loop_margins, sensitivity, complementary_sensitivity (margins.hpp).
#include "gimbal/tune/margins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gimbal::tune {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kTinyMagnitude = 1e-300;  // |L| = 0 would make log |L| -inf

bool well_formed(std::span<const double> f, std::span<const std::complex<double>> l) {
  if (f.size() != l.size() || f.size() < 2) {
    return false;
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(f[i]) || !(f[i] > 0.0) || (i > 0 && !(f[i] > f[i - 1])) ||
        !std::isfinite(l[i].real()) || !std::isfinite(l[i].imag())) {
      return false;
    }
  }
  return true;
}

/// arg L along the grid, continuous (no 360 deg jumps between neighbours), in radians.
std::vector<double> unwrapped_phase(std::span<const std::complex<double>> l) {
  std::vector<double> p;
  p.reserve(l.size());
  double previous_arg = 0.0;
  double unwrapped = 0.0;
  for (const std::complex<double>& v : l) {
    const double a = std::arg(v);
    double d = p.empty() ? a : a - previous_arg;
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    unwrapped = p.empty() ? a : unwrapped + d;
    p.push_back(unwrapped);
    previous_arg = a;
  }
  return p;
}

double wrap_degrees(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w > 180.0) {
    w -= 360.0;
  } else if (w <= -180.0) {
    w += 360.0;
  }
  return w;
}

double lerp(double a, double b, double t) { return a + t * (b - a); }

struct LoopGrid {
  std::vector<double> log_f;
  std::vector<double> log_mag;
  std::vector<double> phase;
};

void find_gain_crossover(const LoopGrid& g, LoopMargins& m) {
  for (std::size_t i = 0; i + 1 < g.log_f.size(); ++i) {
    const double a = g.log_mag[i];
    const double b = g.log_mag[i + 1];
    if ((a >= 0.0) == (b >= 0.0)) {
      continue;
    }
    const double t = a / (a - b);
    const double pm = wrap_degrees(180.0 + kRadToDeg * lerp(g.phase[i], g.phase[i + 1], t));
    if (!m.phase_margin_found || std::abs(pm) < std::abs(m.phase_margin_deg)) {
      m.phase_margin_found = true;
      m.phase_margin_deg = pm;
      m.gain_crossover_hz = std::exp(lerp(g.log_f[i], g.log_f[i + 1], t));
    }
  }
}

void find_phase_crossover(const LoopGrid& g, LoopMargins& m) {
  const double turn = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i + 1 < g.log_f.size(); ++i) {
    const double a = g.phase[i];
    const double b = g.phase[i + 1];
    if (a == b) {
      continue;
    }
    // Every -180 deg + k 360 deg in [min(a, b), max(a, b)).
    const double lo = std::min(a, b);
    const double hi = std::max(a, b);
    for (double k = std::ceil((lo + std::numbers::pi) / turn); - std::numbers::pi + k * turn < hi;
         k += 1.0) {
      const double t = (-std::numbers::pi + k * turn - a) / (b - a);
      const double gm = -20.0 * lerp(g.log_mag[i], g.log_mag[i + 1], t) / std::numbers::ln10;
      if (!m.gain_margin_found || std::abs(gm) < std::abs(m.gain_margin_db)) {
        m.gain_margin_found = true;
        m.gain_margin_db = gm;
        m.phase_crossover_hz = std::exp(lerp(g.log_f[i], g.log_f[i + 1], t));
      }
    }
  }
}

double bandwidth_of(const LoopGrid& g, std::span<const std::complex<double>> l) {
  const double level = std::log(1.0 / std::numbers::sqrt2);
  std::vector<double> log_t;
  log_t.reserve(l.size());
  for (const std::complex<double>& v : l) {
    log_t.push_back(std::log(std::max(std::abs(v / (1.0 + v)), kTinyMagnitude)));
  }
  if (log_t.empty() || !(log_t.front() >= level)) {
    return 0.0;
  }
  for (std::size_t i = 0; i + 1 < log_t.size(); ++i) {
    if (log_t[i + 1] < level) {
      const double t = (log_t[i] - level) / (log_t[i] - log_t[i + 1]);
      return std::exp(lerp(g.log_f[i], g.log_f[i + 1], t));
    }
  }
  return 0.0;
}

}  // namespace

LoopMargins loop_margins(std::span<const double> f_hz, std::span<const std::complex<double>> L) {
  if (!well_formed(f_hz, L)) {
    return {kNan, kNan, kNan, kNan, kNan, false, false};
  }
  LoopGrid g;
  g.log_f.reserve(f_hz.size());
  g.log_mag.reserve(f_hz.size());
  for (std::size_t i = 0; i < f_hz.size(); ++i) {
    g.log_f.push_back(std::log(f_hz[i]));
    g.log_mag.push_back(std::log(std::max(std::abs(L[i]), kTinyMagnitude)));
  }
  g.phase = unwrapped_phase(L);
  LoopMargins m{kInf, kNan, kInf, kNan, 0.0, false, false};
  find_gain_crossover(g, m);
  find_phase_crossover(g, m);
  m.closed_loop_bandwidth_hz = bandwidth_of(g, L);
  return m;
}

std::vector<std::complex<double>> sensitivity(std::span<const std::complex<double>> L) {
  std::vector<std::complex<double>> s(L.size());
  std::transform(L.begin(), L.end(), s.begin(),
                 [](std::complex<double> l) { return 1.0 / (1.0 + l); });
  return s;
}

std::vector<std::complex<double>> complementary_sensitivity(
    std::span<const std::complex<double>> L) {
  std::vector<std::complex<double>> t(L.size());
  std::transform(L.begin(), L.end(), t.begin(),
                 [](std::complex<double> l) { return l / (1.0 + l); });
  return t;
}

}  // namespace gimbal::tune
