// Every refusal of estimate_h1, estimate_from_excitation and fit_plant, with its message, and
// loop_margins on malformed input: errors are values, never a throw or a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/margins.hpp"
#include "gimbal/tune/plant_fit.hpp"
#include "tune_simulation.hpp"

namespace gimbal::tune {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' simulation

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class T>
std::string refusal_of(const std::expected<T, std::string>& e) {
  return e.has_value() ? std::string("(accepted)") : e.error();
}

struct RefusalRecord {
  std::vector<double> r = white_noise(8192, 1.0, 41);
  std::vector<double> u = white_noise(8192, 1.0, 42);
  std::vector<double> y = simulate_rigid(u, kInertia, kFriction, 0);
};

TEST(Refusals, EstimateH1) {
  const RefusalRecord d;
  const auto h1 = [&](std::span<const double> u, std::span<const double> y, double fs,
                      WelchOptions o) { return refusal_of(estimate_h1(u, y, fs, o)); };
  EXPECT_EQ(refusal_of(estimate_h1(d.u, d.y, kFs)), "(accepted)");
  const std::span<const double> u(d.u);
  const std::span<const double> y(d.y);
  EXPECT_EQ(h1(u, y.first(8191), kFs, {}), "u has 8192 samples but y has 8191");
  EXPECT_EQ(h1(u.first(4000), y.first(4000), kFs, {}),
            "too few samples: 4000, fewer than one segment of 4096");
  EXPECT_EQ(h1(u, y, kFs, {.segment = 1000}),
            "segment must be a power of two in [16, 4194304] (got 1000)");
  EXPECT_EQ(h1(u, y, kFs, {.segment = 8}),
            "segment must be a power of two in [16, 4194304] (got 8)");
  EXPECT_EQ(h1(u, y, kFs, {.segment = std::size_t{1} << 23U}),
            "segment must be a power of two in [16, 4194304] (got 8388608)");
  EXPECT_EQ(h1(u, y, kFs, {.segment = 0}),
            "segment must be a power of two in [16, 4194304] (got 0)");
  EXPECT_EQ(h1(u, y, kFs, {.overlap = -0.1}), "overlap must be in [0, 0.9] (got -0.1)");
  EXPECT_EQ(h1(u, y, kFs, {.overlap = 0.95}), "overlap must be in [0, 0.9] (got 0.95)");
  EXPECT_EQ(h1(u, y, kFs, {.overlap = kNaN}), "overlap must be in [0, 0.9] (got nan)");
  EXPECT_EQ(h1(u, y, 0.0, {}), "sample rate must be finite and > 0 (got 0 Hz)");
  EXPECT_EQ(h1(u, y, -2000.0, {}), "sample rate must be finite and > 0 (got -2000 Hz)");
  EXPECT_EQ(h1(u, y, kInf, {}), "sample rate must be finite and > 0 (got inf Hz)");
  EXPECT_EQ(h1(u, y, kNaN, {}), "sample rate must be finite and > 0 (got nan Hz)");
  std::vector<double> bad = d.u;
  bad[123] = kNaN;
  EXPECT_EQ(h1(bad, y, kFs, {}), "u[123] is not finite (nan)");
  bad = d.y;
  bad[8191] = -kInf;
  EXPECT_EQ(h1(u, bad, kFs, {}), "y[8191] is not finite (-inf)");
  const std::vector<double> constant(8192, 0.7);
  EXPECT_EQ(h1(constant, y, kFs, {}), "u has no power (it is constant)");
  EXPECT_EQ(h1(std::vector<double>(8192, 0.0), y, kFs, {}), "u has no power (it is constant)");
  // A constant output is a response of zero, not a refusal; the coherence is 0 there.
  const auto flat = estimate_h1(u, constant, kFs);
  ASSERT_TRUE(flat.has_value());
  EXPECT_EQ(flat->coherence[10], 0.0);
  EXPECT_EQ(flat->h[10], std::complex<double>(0.0, 0.0));
}

TEST(Refusals, EstimateFromExcitation) {
  const RefusalRecord d;
  const auto ex = [&](std::span<const double> r, std::span<const double> u,
                      std::span<const double> y, double fs, WelchOptions o) {
    return refusal_of(estimate_from_excitation(r, u, y, fs, o));
  };
  const std::span<const double> r(d.r);
  const std::span<const double> u(d.u);
  const std::span<const double> y(d.y);
  EXPECT_EQ(ex(r, u, y, kFs, {}), "(accepted)");
  EXPECT_EQ(ex(r, u.first(8000), y, kFs, {}), "r has 8192 samples but u has 8000");
  EXPECT_EQ(ex(r, u, y.first(8000), kFs, {}), "r has 8192 samples but y has 8000");
  EXPECT_EQ(ex(r.first(100), u.first(100), y.first(100), kFs, {}),
            "too few samples: 100, fewer than one segment of 4096");
  EXPECT_EQ(ex(r, u, y, kFs, {.segment = 3000}),
            "segment must be a power of two in [16, 4194304] (got 3000)");
  EXPECT_EQ(ex(r, u, y, kFs, {.overlap = 1.0}), "overlap must be in [0, 0.9] (got 1)");
  EXPECT_EQ(ex(r, u, y, -kInf, {}), "sample rate must be finite and > 0 (got -inf Hz)");
  std::vector<double> bad = d.r;
  bad[7] = kInf;
  EXPECT_EQ(ex(bad, u, y, kFs, {}), "r[7] is not finite (inf)");
  bad = d.u;
  bad[0] = kNaN;
  EXPECT_EQ(ex(r, bad, y, kFs, {}), "u[0] is not finite (nan)");
  bad = d.y;
  bad[4096] = kNaN;
  EXPECT_EQ(ex(r, u, bad, kFs, {}), "y[4096] is not finite (nan)");
  const std::vector<double> constant(8192, -1.5);
  EXPECT_EQ(ex(constant, u, y, kFs, {}), "r has no power (it is constant)");
  EXPECT_EQ(ex(r, constant, y, kFs, {}), "u has no power (it is constant)");
}

TEST(Refusals, FitPlantTooLittleCoherence) {
  // The rate is pure noise, unrelated to the torque: about 1/57 of coherence everywhere.
  const std::vector<double> u = white_noise(kRecord, 1.0, 43);
  const std::vector<double> y = white_noise(kRecord, 0.01, 44);
  const auto r = estimate_h1(u, y, kFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(refusal_of(fit_plant(*r)),
            "too little coherence: 0 of 1841 bins above 0.8 in [1, 900] Hz (need 8)");
  // Too narrow a band is refused the same way, with its count.
  const std::vector<double> good = simulate_rigid(u, kInertia, kFriction, 0);
  const auto ok = estimate_h1(u, good, kFs);
  ASSERT_TRUE(ok.has_value());
  FitOptions narrow;
  narrow.f_min_hz = 100.0;
  narrow.f_max_hz = 103.0;
  EXPECT_EQ(refusal_of(fit_plant(*ok, narrow)),
            "too little coherence: 6 of 6 bins above 0.8 in [100, 103] Hz (need 8)");
  EXPECT_EQ(refusal_of(fit_plant(FrequencyResponse{})),
            "too little coherence: 0 of 0 bins above 0.8 in [1, inf] Hz (need 8)");
}

TEST(Refusals, FitPlantInertiaNotPositive) {
  // The rate's sign reversed (a gyro mounted the other way): G = -1 / (J s + b).
  const std::vector<double> u = white_noise(kRecord, 1.0, 45);
  std::vector<double> y = simulate_rigid(u, kInertia, kFriction, 0);
  for (double& v : y) {
    v = -v;
  }
  const auto r = estimate_h1(u, y, kFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  const std::string why = refusal_of(fit_plant(*r));
  EXPECT_EQ(why.rfind("fitted inertia is not positive (J = -0.1", 0), 0U) << why;
  EXPECT_NE(why.find("same sign"), std::string::npos) << why;
}

TEST(Refusals, FitPlantMalformedInputAndOptions) {
  const std::vector<double> u = white_noise(kRecord, 1.0, 46);
  const auto r = estimate_h1(u, simulate_rigid(u, kInertia, kFriction, 0), kFs);
  ASSERT_TRUE(r.has_value());
  FrequencyResponse cut = *r;
  cut.coherence.pop_back();
  EXPECT_EQ(refusal_of(fit_plant(cut)),
            "malformed response: 2048 frequencies, 2048 values, 2047 coherences");
  const auto with = [&](auto change) {
    FitOptions o;
    change(o);
    return refusal_of(fit_plant(*r, o));
  };
  EXPECT_EQ(with([](FitOptions& o) { o.min_coherence = 1.5; }),
            "min_coherence must be in [0, 1] (got 1.5)");
  EXPECT_EQ(with([](FitOptions& o) { o.min_coherence = kNaN; }),
            "min_coherence must be in [0, 1] (got nan)");
  EXPECT_EQ(with([](FitOptions& o) { o.f_max_hz = 0.5; }),
            "the band must have 0 <= f_min_hz < f_max_hz, or f_max_hz 0 (got 1 .. 0.5 Hz)");
  EXPECT_EQ(with([](FitOptions& o) { o.f_min_hz = -1.0; }),
            "the band must have 0 <= f_min_hz < f_max_hz, or f_max_hz 0 (got -1 .. 0 Hz)");
  EXPECT_EQ(with([](FitOptions& o) { o.max_resonances = 5; }),
            "max_resonances must be at most 4 (got 5)");
  EXPECT_EQ(with([](FitOptions& o) { o.max_delay_s = -0.001; }),
            "max_delay_s must be finite and >= 0 (got -0.001)");
  // Non-finite values in the response are bins the fit cannot use, not a crash.
  FrequencyResponse holes = *r;
  for (std::size_t k = 0; k < holes.h.size(); k += 2) {
    holes.h[k] = {kNaN, 0.0};
  }
  const auto fit = fit_plant(holes);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  EXPECT_NEAR(fit->inertia_kg_m2, kInertia, 0.01 * kInertia);
}

TEST(Refusals, LoopMarginsOfMalformedInput) {
  const std::vector<double> f{1.0, 2.0, 3.0};
  const std::vector<std::complex<double>> l{{2.0, 0.0}, {1.0, 0.0}};
  const LoopMargins m = loop_margins(f, l);
  EXPECT_FALSE(m.gain_margin_found);
  EXPECT_FALSE(m.phase_margin_found);
  EXPECT_TRUE(std::isnan(m.phase_margin_deg));
  EXPECT_TRUE(std::isnan(m.closed_loop_bandwidth_hz));
  const std::vector<double> down{2.0, 1.0};
  EXPECT_FALSE(loop_margins(down, l).phase_margin_found);
  const std::vector<std::complex<double>> nan_l{{kNaN, 0.0}, {1.0, 0.0}};
  EXPECT_FALSE(loop_margins(std::span<const double>(f).first(2), nan_l).phase_margin_found);
  EXPECT_FALSE(loop_margins({}, {}).phase_margin_found);
}

}  // namespace
}  // namespace gimbal::tune
