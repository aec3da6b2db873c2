// The generator, its streams and its Gaussian.
#include "gimbal/scenario/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gimbal::sim {
namespace {

TEST(SplitMix64, MatchesTheReferenceSequence) {
  // Reference outputs of splitmix64.c for seed 1234567.
  SplitMix64 sm(1234567);
  const std::array<std::uint64_t, 5> expected = {6457827717110365317ULL, 3203168211198807973ULL,
                                                 9817491932198370423ULL, 4593380528125082431ULL,
                                                 16408922859458223821ULL};
  for (const std::uint64_t e : expected) {
    EXPECT_EQ(sm.next(), e);
  }
}

TEST(Xoshiro256StarStar, MatchesTheReferenceSequence) {
  // xoshiro256starstar.c from the state {1, 2, 3, 4}.
  Xoshiro256StarStar x(std::array<std::uint64_t, 4>{1, 2, 3, 4});
  EXPECT_EQ(x.next(), 11520ULL);
  EXPECT_EQ(x.next(), 0ULL);
  EXPECT_EQ(x.next(), 1509978240ULL);
  EXPECT_EQ(x.next(), 1215971899390074240ULL);
}

TEST(Rng, StreamOutputIsPinnedForEveryPlatform) {
  // Golden values (computed independently): a change of the stream derivation or of the
  // generator changes every simulation's noise, and must show here.
  Rng a(1, StreamId::kDtgRateNoise);
  EXPECT_EQ(a.next_u64(), 6287443135746491318ULL);
  EXPECT_EQ(a.next_u64(), 18335548864347383957ULL);
  EXPECT_EQ(a.next_u64(), 3228334867845905517ULL);
  Rng b(42, 7);
  EXPECT_EQ(b.next_u64(), 4699384931652822367ULL);
  EXPECT_EQ(b.next_u64(), 1067384465363840624ULL);
  EXPECT_EQ(b.next_u64(), 14956124373311899493ULL);
}

TEST(Rng, GaussianSequenceIsPinned) {
  // Polar method, first value of a pair then the second.
  Rng r(1, StreamId::kDtgRateNoise);
  const std::array<double, 4> expected = {-0.8845528144670946, 0.5450529183571732,
                                          0.2298066633694436, -0.7500254676475626};
  for (const double e : expected) {
    EXPECT_NEAR(r.gaussian(), e, 1e-15);
  }
}

TEST(Rng, SameSeedAndStreamReproduceTheSequence) {
  Rng a(123, 5);
  Rng b(123, 5);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.next_u64(), b.next_u64());
    ASSERT_EQ(a.gaussian(), b.gaussian());
  }
}

TEST(Rng, StreamDoesNotDependOnOtherStreamsBeingDrawn) {
  Rng alone(9, StreamId::kInsEulerError);
  std::vector<double> reference;
  for (int i = 0; i < 200; ++i) {
    reference.push_back(alone.gaussian());
  }
  Rng a(9, StreamId::kInsEulerError);
  Rng other(9, StreamId::kDtgRateNoise);
  Rng another(9, StreamId::kRunnerFirst);
  for (int i = 0; i < 200; ++i) {
    static_cast<void>(other.gaussian());
    static_cast<void>(another.next_u64());
    ASSERT_EQ(a.gaussian(), reference[static_cast<std::size_t>(i)]);
  }
}

double correlation(Rng a, Rng b, int n) {
  double sab = 0.0;
  double saa = 0.0;
  double sbb = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = a.gaussian();
    const double y = b.gaussian();
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(Rng, DistinctStreamsAndSeedsAreUncorrelated) {
  constexpr int kN = 200000;
  const double bound = 5.0 / std::sqrt(kN);  // 5 sigma of a sample correlation
  EXPECT_LT(std::abs(correlation(Rng(1, 1), Rng(1, 2), kN)), bound);
  EXPECT_LT(std::abs(correlation(Rng(1, 1), Rng(2, 1), kN)), bound);
  // Swapping seed and stream must not give the same stream.
  EXPECT_LT(std::abs(correlation(Rng(3, 4), Rng(4, 3), kN)), bound);
  // Neighbouring seeds (Monte Carlo runs) too.
  EXPECT_LT(std::abs(correlation(Rng(1000, 0x0103), Rng(1001, 0x0103), kN)), bound);
}

TEST(Rng, UniformIsInTheUnitIntervalWithMeanOneHalf) {
  Rng r(5, 5);
  constexpr int kN = 1000000;
  double sum = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Var(U) = 1/12.
  EXPECT_NEAR(sum / kN, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kN));
}

TEST(Rng, GaussianHasZeroMeanUnitVarianceAndNormalShape) {
  Rng r(77, 3);
  constexpr int kN = 1000000;
  double s1 = 0.0;
  double s2 = 0.0;
  double s4 = 0.0;
  int inside_one_sigma = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = r.gaussian();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    inside_one_sigma += std::abs(x) < 1.0 ? 1 : 0;
  }
  const double n = kN;
  // 5-sigma bounds of each estimator: Var(x) = 1, Var(x^2) = 2, Var(x^4) = 105 - 9.
  EXPECT_NEAR(s1 / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  const double p = 0.682689492137;
  EXPECT_NEAR(inside_one_sigma / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n));
}

}  // namespace
}  // namespace gimbal::sim
