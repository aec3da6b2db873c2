// The notch filters of the inner loop, in frequency (the designed response against the analog
// prototype's) and in time (a sine through the filter, sample by sample).
#include "gimbal/control/notch_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace gimbal::ctl {
namespace {

constexpr double kFs = 2000.0;

BiquadCoefficients designed(const NotchConfig& c, double fs = kFs) {
  BiquadCoefficients q;
  EXPECT_EQ(design_notch(c, fs, q), NotchStatus::kOk);
  return q;
}

double db(double gain) { return 20.0 * std::log10(gain); }

/// The analog prototype's gain at the prewarped frequency of f.
double prototype_gain(const NotchConfig& c, double f, double fs) {
  const double t0 = std::tan(std::numbers::pi * c.center_hz / fs);
  const double warp = std::tan(std::numbers::pi * f / fs) / t0;  // w / w0
  // The damping ratio that makes the discrete band bandwidth_hz wide (notch_filter.hpp).
  const double zp = std::tan(std::numbers::pi * c.bandwidth_hz / fs) * (1.0 + t0 * t0) / (2.0 * t0);
  const double zz = zp * std::pow(10.0, -c.depth_db / 20.0);
  const double re = 1.0 - warp * warp;
  return std::hypot(re, 2.0 * zz * warp) / std::hypot(re, 2.0 * zp * warp);
}

TEST(NotchFilter, TheCenterIsAttenuatedByTheDepthExactly) {
  for (const double depth : {3.0, 20.0, 40.0, 80.0}) {
    const NotchConfig c{.center_hz = 150.0, .bandwidth_hz = 30.0, .depth_db = depth};
    EXPECT_NEAR(db(biquad_response(designed(c), 150.0, kFs).gain), -depth, 1e-6) << depth;
  }
}

TEST(NotchFilter, DcAndNyquistPassUnchanged) {
  const NotchConfig c{.center_hz = 600.0, .bandwidth_hz = 400.0, .depth_db = 30.0};
  const BiquadCoefficients q = designed(c);
  EXPECT_NEAR(biquad_response(q, 0.0, kFs).gain, 1.0, 1e-12);
  EXPECT_NEAR(biquad_response(q, kFs / 2.0, kFs).gain, 1.0, 1e-12);
  EXPECT_NEAR(q.b0 + q.b1 + q.b2, 1.0 + q.a1 + q.a2, 1e-12);  // DC gain 1, from the taps
}

TEST(NotchFilter, TheResponseIsThePrewarpedPrototypes) {
  const NotchConfig c{.center_hz = 150.0, .bandwidth_hz = 40.0, .depth_db = 25.0};
  const BiquadCoefficients q = designed(c);
  for (double f = 1.0; f < 990.0; f *= 1.07) {
    EXPECT_NEAR(biquad_response(q, f, kFs).gain, prototype_gain(c, f, kFs), 1e-9) << f;
  }
}

TEST(NotchFilter, TheMinus3DbBandIsTheBandwidthWide) {
  const NotchConfig c{.center_hz = 150.0, .bandwidth_hz = 30.0, .depth_db = 60.0};
  const BiquadCoefficients q = designed(c);
  // Walk out from the center to the -3 dB points on each side.
  auto edge = [&](double step_hz) {
    double f = c.center_hz;
    while (biquad_response(q, f, kFs).gain < std::sqrt(0.5)) {
      f += step_hz;
    }
    return f;
  };
  const double width = edge(0.001) - edge(-0.001);
  EXPECT_NEAR(width, 30.0, 0.003);  // the walk's step
  // So is a wide notch high in the band, where the bilinear warp is strong.
  const NotchConfig wide{.center_hz = 700.0, .bandwidth_hz = 200.0, .depth_db = 60.0};
  const BiquadCoefficients qw = designed(wide);
  const double edge_gain = std::sqrt((1.0 + 1e-6) / 2.0);  // sqrt((1 + g0^2) / 2), g0 = -60 dB
  double lo = 700.0;
  while (biquad_response(qw, lo, kFs).gain < edge_gain) {
    lo -= 0.001;
  }
  double hi = 700.0;
  while (biquad_response(qw, hi, kFs).gain < edge_gain) {
    hi += 0.001;
  }
  EXPECT_NEAR(hi - lo, 200.0, 0.003);
  // Half a decade away the notch costs less than 0.2 dB.
  EXPECT_GT(db(biquad_response(q, 47.0, kFs).gain), -0.2);
  EXPECT_GT(db(biquad_response(q, 475.0, kFs).gain), -0.2);
}

/// The steady-state amplitude of a unit sine at f through the filter (time domain).
double sine_through(Biquad& b, double f, double fs) {
  double peak = 0.0;
  const int n = static_cast<int>(20.0 * fs);  // 20 s: the 0.02-damped transient is gone
  for (int i = 0; i < n; ++i) {
    const double y = b.step(std::sin(2.0 * std::numbers::pi * f * i / fs));
    if (i > n - static_cast<int>(fs)) {
      peak = std::max(peak, std::abs(y));
    }
  }
  return peak;
}

TEST(NotchFilter, ASineAtTheCenterIsTakenOutSampleBySample) {
  const NotchConfig c{.center_hz = 150.0, .bandwidth_hz = 30.0, .depth_db = 40.0};
  const BiquadCoefficients q = designed(c);
  Biquad at_center(q);
  EXPECT_NEAR(sine_through(at_center, 150.0, kFs), 0.01, 0.0005);
  Biquad below(q);
  EXPECT_NEAR(sine_through(below, 20.0, kFs), biquad_response(q, 20.0, kFs).gain, 1e-3);
  Biquad step(q);
  double y = 0.0;
  for (int i = 0; i < 4000; ++i) {
    y = step.step(1.0);
  }
  EXPECT_NEAR(y, 1.0, 1e-9);  // a constant torque passes
}

TEST(NotchFilter, ABadSampleResetsTheStateAndPassesThrough) {
  Biquad b(designed({.center_hz = 150.0, .bandwidth_hz = 30.0, .depth_db = 40.0}));
  for (int i = 0; i < 100; ++i) {
    (void)b.step(std::sin(0.3 * i));
  }
  EXPECT_TRUE(std::isnan(b.step(std::numeric_limits<double>::quiet_NaN())));
  Biquad fresh(b.coefficients());
  EXPECT_EQ(b.step(0.5), fresh.step(0.5));  // as from rest: no NaN kept in the state
}

TEST(NotchFilter, BadParametersAreRefusedWithTheirReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Refusal {
    NotchConfig c;
    double fs;
    NotchStatus want;
  };
  const Refusal cases[] = {
      {{nan, 30.0, 20.0}, kFs, NotchStatus::kNotFinite},
      {{150.0, inf, 20.0}, kFs, NotchStatus::kNotFinite},
      {{150.0, 30.0, 20.0}, nan, NotchStatus::kNotFinite},
      {{150.0, 30.0, 20.0}, 0.0, NotchStatus::kBadSampleRate},
      {{0.0, 30.0, 20.0}, kFs, NotchStatus::kBadCenter},
      {{-5.0, 30.0, 20.0}, kFs, NotchStatus::kBadCenter},
      {{900.0, 30.0, 20.0}, kFs, NotchStatus::kBadCenter},  // 0.45 fs
      {{150.0, 0.0, 20.0}, kFs, NotchStatus::kBadBandwidth},
      {{150.0, 301.0, 20.0}, kFs, NotchStatus::kBadBandwidth},  // zeta_p > 1
      {{150.0, 1000.0, 20.0}, kFs, NotchStatus::kBadBandwidth},
      {{150.0, 30.0, 0.0}, kFs, NotchStatus::kBadDepth},
      {{150.0, 30.0, 81.0}, kFs, NotchStatus::kBadDepth},
  };
  for (const Refusal& k : cases) {
    BiquadCoefficients q{.b0 = 7.0};
    EXPECT_EQ(design_notch(k.c, k.fs, q), k.want) << to_string(k.want);
    EXPECT_EQ(q.b0, 7.0);  // left as it was
  }
}

TEST(NotchCascade, TwoNotchesMultiplyAndARefusalKeepsWhatWasThere) {
  std::array<NotchConfig, kMaxNotchesPerAxis> n{};
  n[0] = {.center_hz = 150.0, .bandwidth_hz = 30.0, .depth_db = 20.0};
  n[1] = {.center_hz = 420.0, .bandwidth_hz = 80.0, .depth_db = 30.0};
  NotchCascade c;
  ASSERT_EQ(c.configure(n, 2, kFs), NotchStatus::kOk);
  EXPECT_NEAR(db(c.response(150.0).gain),
              -20.0 + db(biquad_response(designed(n[1]), 150.0, kFs).gain), 1e-9);
  EXPECT_NEAR(db(c.response(420.0).gain),
              -30.0 + db(biquad_response(designed(n[0]), 420.0, kFs).gain), 1e-9);

  n[1].depth_db = -1.0;
  std::size_t failed = 99;
  EXPECT_EQ(c.configure(n, 2, kFs, &failed), NotchStatus::kBadDepth);
  EXPECT_EQ(failed, 1U);
  EXPECT_EQ(c.size(), 2U);
  EXPECT_NEAR(db(c.response(420.0).gain),
              -30.0 + db(biquad_response(designed(n[0]), 420.0, kFs).gain), 1e-9);
  EXPECT_EQ(c.configure(n, 5, kFs), NotchStatus::kTooMany);

  NotchCascade none;
  EXPECT_EQ(none.step(0.25), 0.25);  // no notch: the signal as it is
}

}  // namespace
}  // namespace gimbal::ctl
