// The stabilization-accuracy report (accuracy.hpp) on records with known answers: a sine rate
// (its angle RMS A / (w sqrt 2) in its band, nothing in the others, a constant rate reported
// as drift and not as jitter), white rate noise (the band RMS of its analytic angle PSD), a
// known first-order rejection s / (s + w0) simulated with the bilinear transform, the low-
// coherence rule, the specification's verdicts and every refusal with its message.
#include "gimbal/tune/accuracy.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tune_simulation.hpp"

namespace gimbal::tune {
namespace {

constexpr double kAccuracyFs = 2000.0;
constexpr double kAccuracyTwoPi = 2.0 * std::numbers::pi;
constexpr double kAccuracyNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kAccuracyInf = std::numeric_limits<double>::infinity();
constexpr double kAccuracySineHz = 30.0;
constexpr double kAccuracySineAngleUrad = 50.0;  // angle amplitude
constexpr double kAccuracyDriftRadS = 1e-4;      // 100 urad/s
constexpr double kAccuracyCornerHz = 20.0;       // w0 of s / (s + w0)

/// A rate whose angle is a sine of kAccuracySineAngleUrad at kAccuracySineHz, plus `drift`.
std::vector<double> accuracy_sine_rate(std::size_t n, double drift_rad_s) {
  const double w = kAccuracyTwoPi * kAccuracySineHz;
  const double amplitude = w * kAccuracySineAngleUrad * 1e-6;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kAccuracyFs;
    x[i] = drift_rad_s + amplitude * std::cos(w * t + 0.3);
  }
  return x;
}

/// s / (s + w0) by the bilinear transform (exact at the pre-warped frequency; within 0.01 dB
/// of the continuous response up to 100 Hz at 2 kHz).
std::vector<double> accuracy_high_pass(std::span<const double> x, double corner_hz) {
  const double k = 2.0 * kAccuracyFs;
  const double w0 = kAccuracyTwoPi * corner_hz;
  std::vector<double> y(x.size());
  double x1 = 0.0;
  double y1 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    y[i] = (k * (x[i] - x1) + (k - w0) * y1) / (k + w0);
    x1 = x[i];
    y1 = y[i];
  }
  return y;
}

double accuracy_high_pass_db(double f_hz, double corner_hz) {
  return 20.0 * std::log10(f_hz / std::hypot(f_hz, corner_hz));
}

std::vector<double> accuracy_sum(std::span<const double> a, std::span<const double> b) {
  std::vector<double> s(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    s[i] = a[i] + b[i];
  }
  return s;
}

template <class T>
std::string accuracy_refusal(const std::expected<T, std::string>& e) {
  return e.has_value() ? std::string("(accepted)") : e.error();
}

TEST(Accuracy, SineRateGivesItsAngleRmsInItsBandOnly) {
  const std::vector<double> rate = accuracy_sine_rate(120'000, kAccuracyDriftRadS);
  const auto r = measure_accuracy(rate, {}, kAccuracyFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_FALSE(r->rejection.has_value());
  const double expected = kAccuracySineAngleUrad / std::numbers::sqrt2;  // A / (w sqrt 2)
  const JitterReport& j = r->jitter;
  ASSERT_EQ(j.bands.size(), 3U);
  std::printf(
      "sine 30 Hz, %.4f urad RMS expected: bands %.6f / %.4f / %.6f urad, total %.4f, "
      "mean %.6f urad/s\n",
      expected, j.bands[0].rms_urad, j.bands[1].rms_urad, j.bands[2].rms_urad, j.total_rms_urad,
      j.mean_rate_urad_s);
  EXPECT_NEAR(j.bands[1].rms_urad, expected, 0.02 * expected);
  EXPECT_LT(j.bands[0].rms_urad, 1e-3 * expected);
  EXPECT_LT(j.bands[2].rms_urad, 1e-3 * expected);
  EXPECT_TRUE(j.total_measurable);
  EXPECT_NEAR(j.total_rms_urad, expected, 0.02 * expected);
  // The constant rate is drift, reported apart, and not part of the jitter.
  EXPECT_NEAR(j.mean_rate_urad_s, kAccuracyDriftRadS * 1e6, 1e-3);
  const auto still =
      measure_accuracy(std::vector<double>(8192, kAccuracyDriftRadS), {}, kAccuracyFs);
  ASSERT_TRUE(still.has_value()) << still.error();
  EXPECT_EQ(still->jitter.total_rms_urad, 0.0);
  EXPECT_NEAR(still->jitter.mean_rate_urad_s, 100.0, 1e-9);
  // Adjacent bands add up exactly: [10, 30) and [30, 100) are [10, 100).
  const auto a = band_jitter(j, {.f_lo_hz = 10.0, .f_hi_hz = 30.0});
  const auto b = band_jitter(j, {.f_lo_hz = 30.0, .f_hi_hz = 100.0});
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_NEAR(std::hypot(a->rms_urad, b->rms_urad), j.bands[1].rms_urad,
              1e-9 * j.bands[1].rms_urad);
}

TEST(Accuracy, WhiteRateNoiseGivesTheAnalyticBandRms) {
  // One-sided rate PSD 2 sigma^2 / fs; the angle's is that over w^2, so a band holds
  // S / (4 pi^2) (1 / f_lo - 1 / f_hi). 600 s: over 40 other seeds the 1-10 Hz band (weighted
  // by 1/f^2, so few bins count) scatters by 1.0 % (worst 2.0 %) about the analytic RMS, the
  // others by 0.4 and 0.15 %, with no bias above 0.1 %.
  const double sigma = 1e-3;  // rad/s
  const std::vector<double> rate = test::white_noise(1'200'000, sigma, 20240615);
  const auto r = measure_accuracy(rate, {}, kAccuracyFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  const double psd = 2.0 * sigma * sigma / kAccuracyFs;
  double total = 0.0;
  for (const BandJitter& b : r->jitter.bands) {
    const double var =
        psd / (kAccuracyTwoPi * kAccuracyTwoPi) * (1.0 / b.band.f_lo_hz - 1.0 / b.band.f_hi_hz);
    const double expected = std::sqrt(var) * 1e6;
    total += expected * expected;
    std::printf("white noise [%g, %g) Hz: %.4f urad, analytic %.4f (%+.2f %%)\n", b.band.f_lo_hz,
                b.band.f_hi_hz, b.rms_urad, expected, 100.0 * (b.rms_urad / expected - 1.0));
    EXPECT_TRUE(b.measurable);
    EXPECT_NEAR(b.rms_urad, expected, 0.05 * expected) << b.band.f_lo_hz;
  }
  EXPECT_NEAR(r->jitter.total_rms_urad, std::sqrt(total), 0.05 * std::sqrt(total));
}

TEST(Accuracy, RecoversAFirstOrderRejection) {
  // The base's rate (white), the sight's its s / (s + w0) plus a little noise of its own.
  const std::size_t n = 240'000;
  const std::vector<double> base = test::white_noise(n, 0.05, 7);
  const std::vector<double> sight =
      accuracy_sum(accuracy_high_pass(base, kAccuracyCornerHz), test::white_noise(n, 1e-4, 8));
  const auto r = measure_accuracy(sight, base, kAccuracyFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  ASSERT_TRUE(r->rejection.has_value());
  for (const double f : {5.0, 20.0, 100.0}) {
    const RejectionAt at = rejection_at(*r->rejection, f);
    const double truth = accuracy_high_pass_db(f, kAccuracyCornerHz);
    std::printf("rejection at %g Hz: %.3f dB, analytic %.3f dB\n", f, at.response_db, truth);
    ASSERT_TRUE(at.measurable) << f;
    EXPECT_FALSE(at.upper_bound) << f;
    EXPECT_NEAR(at.response_db, truth, 0.5) << f;
  }
  EXPECT_FALSE(rejection_at(*r->rejection, 0.3).measurable);  // below the first bin
  EXPECT_FALSE(rejection_at(*r->rejection, kAccuracyNaN).measurable);
  EXPECT_TRUE(rejection_at(*r->rejection, 1000.0).measurable);  // the Nyquist bin
}

TEST(Accuracy, LowCoherenceReportsThePsdRatioAsABound) {
  // The sight's own noise dominates the base's rejected motion at low frequency: the coherence
  // is low there, and the report gives sqrt(S_ss / S_bb) >= |H1|, flagged as a bound.
  const std::size_t n = 120'000;
  const std::vector<double> base = test::white_noise(n, 0.05, 11);
  const std::vector<double> sight =
      accuracy_sum(accuracy_high_pass(base, kAccuracyCornerHz), test::white_noise(n, 0.02, 12));
  const auto r = measure_rejection(sight, base, kAccuracyFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  std::size_t low = 0;
  for (std::size_t k = 0; k < r->frequency_hz.size(); ++k) {
    if (r->coherence[k] < r->min_coherence) {
      ++low;
      EXPECT_FALSE(r->from_h1[k]);
      EXPECT_EQ(r->reported_db[k], r->psd_ratio_db[k]);
      EXPECT_GE(r->psd_ratio_db[k], r->h1_db[k]);
    } else {
      EXPECT_EQ(r->reported_db[k], r->h1_db[k]);
    }
  }
  EXPECT_GT(low, 10U);
  const RejectionAt at = rejection_at(*r, 5.0);
  ASSERT_TRUE(at.measurable);
  EXPECT_TRUE(at.upper_bound);
  EXPECT_GT(at.response_db, accuracy_high_pass_db(5.0, kAccuracyCornerHz) + 1.0);
  const RejectionAt high = rejection_at(*r, 200.0);  // the base dominates there
  ASSERT_TRUE(high.measurable);
  EXPECT_FALSE(high.upper_bound);
}

struct AccuracyVerdictRecord {
  std::vector<double> base = test::white_noise(120'000, 1e-4, 21);
  std::vector<double> sight =
      accuracy_sum(accuracy_high_pass(base, kAccuracyCornerHz), accuracy_sine_rate(120'000, 0.0));
};

TEST(Accuracy, SpecificationVerdicts) {
  // Jitter: 35.4 urad in 10-100 Hz (the sine), well under 1 urad elsewhere; response -12.3,
  // -3.0 and -0.17 dB at 5, 20 and 100 Hz.
  const AccuracyVerdictRecord d;
  const auto r = measure_accuracy(d.sight, d.base, kAccuracyFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  AccuracySpec spec;
  spec.jitter = {{{1.0, 10.0}, 1.0}, {{10.0, 100.0}, 30.0}, {{100.0, 500.0}, 1.0}};
  spec.rejection = {{5.0, 10.0}, {20.0, 2.0}, {100.0, 1.0}};
  const auto e = evaluate_accuracy(spec, *r);
  ASSERT_TRUE(e.has_value()) << e.error();
  ASSERT_EQ(e->jitter.size(), 3U);
  ASSERT_EQ(e->rejection.size(), 3U);
  for (const JitterCheck& c : e->jitter) {
    std::printf("jitter [%g, %g) Hz: %.4f urad, limit %g: %s\n", c.band.f_lo_hz, c.band.f_hi_hz,
                c.measured_urad, c.limit_urad, std::string(to_string(c.verdict)).c_str());
  }
  for (const RejectionCheck& c : e->rejection) {
    std::printf("rejection at %g Hz: %.3f dB, limit %g: %s\n", c.frequency_hz, c.measured_db,
                c.limit_db, std::string(to_string(c.verdict)).c_str());
  }
  EXPECT_TRUE(e->jitter[0].pass);
  EXPECT_FALSE(e->jitter[1].pass);
  EXPECT_EQ(e->jitter[1].verdict, Verdict::fail);
  EXPECT_NEAR(e->jitter[1].measured_urad, 35.355, 0.7);
  EXPECT_EQ(e->jitter[1].limit_urad, 30.0);
  EXPECT_TRUE(e->jitter[2].pass);
  EXPECT_TRUE(e->rejection[0].pass);
  EXPECT_NEAR(e->rejection[0].measured_db, 12.3, 0.5);
  EXPECT_TRUE(e->rejection[1].pass);
  EXPECT_FALSE(e->rejection[2].pass);
  EXPECT_EQ(e->rejection[2].verdict, Verdict::fail);
  EXPECT_EQ(e->rejection[2].limit_db, 1.0);
  EXPECT_EQ(e->overall, Verdict::fail);
  EXPECT_FALSE(e->pass);

  // Relaxed where it failed: everything passes.
  spec.jitter[1].max_rms_urad = 40.0;
  spec.rejection[2].min_rejection_db = 0.05;
  const auto ok = evaluate_accuracy(spec, *r);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(ok->overall, Verdict::pass);
  EXPECT_TRUE(ok->pass);

  // A band with 1 bin (0.49 Hz bins), a frequency below the first bin: not measurable, never
  // a pass; a failing item still makes the whole a fail.
  AccuracySpec unmeasurable = spec;
  unmeasurable.jitter = {{{0.6, 1.0}, 100.0}, spec.jitter[0], spec.jitter[1], spec.jitter[2]};
  const auto nm = evaluate_accuracy(unmeasurable, *r);
  ASSERT_TRUE(nm.has_value()) << nm.error();
  EXPECT_EQ(nm->jitter[0].verdict, Verdict::not_measurable);
  EXPECT_EQ(nm->jitter[0].bins, 1U);
  EXPECT_TRUE(std::isnan(nm->jitter[0].measured_urad));
  EXPECT_EQ(nm->jitter[0].note, "1 bin(s) of 0.48828125 Hz in [0.6, 1) Hz: at least 2 needed");
  EXPECT_EQ(nm->overall, Verdict::not_measurable);
  EXPECT_FALSE(nm->pass);
  unmeasurable.rejection = {{0.3, 10.0}};
  const auto below = evaluate_accuracy(unmeasurable, *r);
  ASSERT_TRUE(below.has_value()) << below.error();
  EXPECT_EQ(below->rejection[0].verdict, Verdict::not_measurable);
  EXPECT_EQ(below->rejection[0].note, "no response at 0.3 Hz (bins 0.48828125 .. 1000 Hz)");
  unmeasurable.jitter[2].max_rms_urad = 30.0;
  EXPECT_EQ(evaluate_accuracy(unmeasurable, *r)->overall, Verdict::fail);

  // Rejection limits without a base rate: not measurable.
  const auto no_base = measure_accuracy(d.sight, {}, kAccuracyFs);
  ASSERT_TRUE(no_base.has_value()) << no_base.error();
  const auto nb = evaluate_accuracy(spec, *no_base);
  ASSERT_TRUE(nb.has_value()) << nb.error();
  EXPECT_EQ(nb->rejection[0].verdict, Verdict::not_measurable);
  EXPECT_EQ(nb->rejection[0].note, "no base-motion rate given");
  EXPECT_EQ(nb->overall, Verdict::not_measurable);

  // A report band that is not measurable makes the total not measurable.
  AccuracyOptions coarse;
  coarse.bands = {{0.6, 1.0}, {10.0, 100.0}};
  const auto c = measure_accuracy(d.sight, {}, kAccuracyFs, coarse);
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_FALSE(c->jitter.bands[0].measurable);
  EXPECT_FALSE(c->jitter.total_measurable);
  EXPECT_TRUE(std::isnan(c->jitter.total_rms_urad));
}

TEST(Accuracy, SpecificationRefusals) {
  const auto refusal = [](const AccuracySpec& s, double fs = kAccuracyFs) {
    const auto v = s.validate(fs);
    return v.has_value() ? std::string("(accepted)") : v.error();
  };
  const AccuracySpec good{.jitter = {{{1.0, 10.0}, 5.0}, {{10.0, 100.0}, 5.0}},
                          .rejection = {{5.0, 20.0}, {50.0, 6.0}}};
  EXPECT_EQ(refusal(good), "(accepted)");
  EXPECT_EQ(refusal(AccuracySpec{}), "the specification has no items");
  EXPECT_EQ(refusal(good, 0.0), "sample rate must be finite and > 0 (got 0 Hz)");
  EXPECT_EQ(refusal(good, kAccuracyNaN), "sample rate must be finite and > 0 (got nan Hz)");
  EXPECT_EQ(refusal(good, -kAccuracyInf), "sample rate must be finite and > 0 (got -inf Hz)");
  const auto with_jitter = [&](std::size_t i, JitterLimit l) {
    AccuracySpec s = good;
    s.jitter[i] = l;
    return refusal(s);
  };
  EXPECT_EQ(with_jitter(0, {{kAccuracyNaN, 10.0}, 5.0}),
            "jitter[0]: f_lo_hz must be finite and > 0 (got nan)");
  EXPECT_EQ(with_jitter(1, {{0.0, 10.0}, 5.0}),
            "jitter[1]: f_lo_hz must be finite and > 0 (got 0)");
  EXPECT_EQ(with_jitter(1, {{10.0, kAccuracyInf}, 5.0}),
            "jitter[1]: f_hi_hz must be finite and > 0 (got inf)");
  EXPECT_EQ(with_jitter(1, {{10.0, -5.0}, 5.0}),
            "jitter[1]: f_hi_hz must be finite and > 0 (got -5)");
  EXPECT_EQ(with_jitter(1, {{100.0, 10.0}, 5.0}),
            "jitter[1]: f_hi_hz (10) must be above f_lo_hz (100)");
  EXPECT_EQ(with_jitter(1, {{10.0, 10.0}, 5.0}),
            "jitter[1]: f_hi_hz (10) must be above f_lo_hz (10)");
  EXPECT_EQ(with_jitter(1, {{100.0, 1200.0}, 5.0}),
            "jitter[1]: band [100, 1200) Hz is above the Nyquist frequency (1000 Hz)");
  EXPECT_EQ(with_jitter(1, {{5.0, 20.0}, 5.0}),
            "jitter[1]: band [5, 20) Hz overlaps jitter[0] [1, 10) Hz");
  EXPECT_EQ(with_jitter(1, {{0.5, 1.0}, 5.0}),
            "jitter[1]: band [0.5, 1) Hz comes before jitter[0] [1, 10) Hz (bands must be in "
            "increasing order)");
  EXPECT_EQ(with_jitter(1, {{10.0, 1000.0}, 5.0}), "(accepted)");  // up to Nyquist
  EXPECT_EQ(with_jitter(0, {{1.0, 10.0}, 0.0}),
            "jitter[0]: max_rms_urad must be finite and > 0 (got 0)");
  EXPECT_EQ(with_jitter(1, {{10.0, 100.0}, kAccuracyNaN}),
            "jitter[1]: max_rms_urad must be finite and > 0 (got nan)");
  EXPECT_EQ(with_jitter(1, {{10.0, 100.0}, -kAccuracyInf}),
            "jitter[1]: max_rms_urad must be finite and > 0 (got -inf)");
  const auto with_rejection = [&](std::size_t i, RejectionLimit l) {
    AccuracySpec s = good;
    s.rejection[i] = l;
    return refusal(s);
  };
  EXPECT_EQ(with_rejection(0, {kAccuracyNaN, 20.0}),
            "rejection[0]: frequency_hz must be finite and > 0 (got nan)");
  EXPECT_EQ(with_rejection(1, {-3.0, 20.0}),
            "rejection[1]: frequency_hz must be finite and > 0 (got -3)");
  EXPECT_EQ(with_rejection(1, {1500.0, 20.0}),
            "rejection[1]: 1500 Hz is above the Nyquist frequency (1000 Hz)");
  EXPECT_EQ(with_rejection(1, {5.0, 20.0}),
            "rejection[1]: 5 Hz is not above rejection[0] (5 Hz) (frequencies must be strictly "
            "increasing)");
  EXPECT_EQ(with_rejection(1, {2.0, 20.0}),
            "rejection[1]: 2 Hz is not above rejection[0] (5 Hz) (frequencies must be strictly "
            "increasing)");
  EXPECT_EQ(with_rejection(0, {5.0, 0.0}),
            "rejection[0]: min_rejection_db must be finite and > 0 (got 0)");
  EXPECT_EQ(with_rejection(1, {50.0, kAccuracyInf}),
            "rejection[1]: min_rejection_db must be finite and > 0 (got inf)");
  // evaluate_accuracy validates the spec at the report's sample rate.
  const auto r = measure_accuracy(test::white_noise(8192, 1e-3, 3), {}, 500.0,
                                  AccuracyOptions{.bands = {{1.0, 10.0}}});
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(accuracy_refusal(evaluate_accuracy(good, *r)), "(accepted)");
  AccuracySpec high = good;
  high.jitter[1].band.f_hi_hz = 400.0;
  EXPECT_EQ(accuracy_refusal(evaluate_accuracy(high, *r)),
            "jitter[1]: band [10, 400) Hz is above the Nyquist frequency (250 Hz)");
}

TEST(Accuracy, MeasurementRefusals) {
  const std::vector<double> base = test::white_noise(8192, 0.01, 31);
  const std::vector<double> sight = test::white_noise(8192, 1e-4, 32);
  const std::span<const double> b(base);
  const std::span<const double> s(sight);
  const auto measure = [](std::span<const double> si, std::span<const double> ba, double fs,
                          AccuracyOptions o) {
    return accuracy_refusal(measure_accuracy(si, ba, fs, o));
  };
  EXPECT_EQ(measure(s, b, kAccuracyFs, {}), "(accepted)");
  EXPECT_EQ(measure(s, b.first(8191), kAccuracyFs, {}), "base has 8191 samples but sight has 8192");
  EXPECT_EQ(measure(s.first(4000), {}, kAccuracyFs, {}),
            "too few samples: 4000, fewer than one segment of 4096");
  EXPECT_EQ(measure(s.first(4000), b.first(4000), kAccuracyFs, {}),
            "too few samples: 4000, fewer than one segment of 4096");
  EXPECT_EQ(measure(s, b, 0.0, {}), "sample rate must be finite and > 0 (got 0 Hz)");
  EXPECT_EQ(measure(s, b, -kAccuracyFs, {}), "sample rate must be finite and > 0 (got -2000 Hz)");
  EXPECT_EQ(measure(s, b, kAccuracyInf, {}), "sample rate must be finite and > 0 (got inf Hz)");
  EXPECT_EQ(measure(s, b, kAccuracyNaN, {}), "sample rate must be finite and > 0 (got nan Hz)");
  std::vector<double> bad = sight;
  bad[4321] = kAccuracyNaN;
  EXPECT_EQ(measure(bad, {}, kAccuracyFs, {}), "sight[4321] is not finite (nan)");
  EXPECT_EQ(measure(bad, b, kAccuracyFs, {}), "sight[4321] is not finite (nan)");
  bad = base;
  bad[0] = -kAccuracyInf;
  EXPECT_EQ(measure(s, bad, kAccuracyFs, {}), "base[0] is not finite (-inf)");
  EXPECT_EQ(measure(s, std::vector<double>(8192, 0.2), kAccuracyFs, {}),
            "base has no power (it is constant)");
  EXPECT_EQ(measure(s, b, kAccuracyFs, {.welch = {.segment = 1000}}),
            "segment must be a power of two in [16, 4194304] (got 1000)");
  EXPECT_EQ(measure(s, b, kAccuracyFs, {.min_coherence = 1.5}),
            "min_coherence must be in [0, 1] (got 1.5)");
  EXPECT_EQ(measure(s, b, kAccuracyFs, {.min_coherence = kAccuracyNaN}),
            "min_coherence must be in [0, 1] (got nan)");
  EXPECT_EQ(measure(s, b, 800.0, {}),
            "bands[2]: band [100, 500) Hz is above the Nyquist frequency (400 Hz)");
  EXPECT_EQ(measure(s, b, kAccuracyFs, {.bands = {{10.0, 100.0}, {50.0, 200.0}}}),
            "bands[1]: band [50, 200) Hz overlaps bands[0] [10, 100) Hz");
  EXPECT_EQ(accuracy_refusal(measure_rejection(s, b, kAccuracyFs, {}, -0.1)),
            "min_coherence must be in [0, 1] (got -0.1)");
  const auto j = measure_jitter(s, kAccuracyFs, std::vector<JitterBand>{});
  ASSERT_TRUE(j.has_value()) << j.error();
  EXPECT_EQ(accuracy_refusal(band_jitter(*j, {.f_lo_hz = 20.0, .f_hi_hz = 10.0})),
            "band: f_hi_hz (10) must be above f_lo_hz (20)");
  EXPECT_EQ(accuracy_refusal(band_jitter(JitterReport{}, {.f_lo_hz = 1.0, .f_hi_hz = 10.0})),
            "malformed jitter report (sizes differ or no resolution)");
  // A malformed rejection report is not measurable rather than a crash.
  RejectionReport broken;
  broken.frequency_hz = {1.0, 2.0};
  EXPECT_FALSE(rejection_at(broken, 1.5).measurable);
  EXPECT_FALSE(rejection_at(RejectionReport{}, 1.5).measurable);
}

}  // namespace
}  // namespace gimbal::tune
