// Seeded random numbers for the simulator, reproducible on every platform.
//
// - SplitMix64 (Steele, Lea, Flood 2014) expands one 64-bit seed into generator state.
// - Xoshiro256StarStar (Blackman, Vigna 2018) is the generator: 256-bit state, period 2^256-1.
// - Rng adds a uniform double in [0, 1) from the top 53 bits and a standard normal by
//   Marsaglia's polar method, written here (std::normal_distribution's algorithm is not
//   specified, so its numbers differ between standard libraries).
//
// Streams: Rng(seed, stream_id) hashes the pair into the generator state, so every sensor
// (and every noise process inside a sensor) draws from its own stream. Adding a sensor, or
// drawing more numbers from one stream, never changes what another stream produces.
//
// Reproducibility: the integer sequence and uniform() are bit-exact everywhere. gaussian()
// also needs std::log and std::sqrt: sqrt is exact by IEEE 754, log is within an ulp on every
// libm in use (glibc, newlib, musl agree on nearly all inputs), so normals match to the last
// bit in practice and to 1 ulp at worst. Built with -std=c++23 (no GNU extensions) GCC does
// not contract a*b+c into FMA, so the arithmetic around them is the same on x86 and ARM.
//
// Header-only: these run several times per 0.5 ms sample and must inline.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gimbal::sim {

/// The SplitMix64 output function (a bijection of 64-bit words).
[[nodiscard]] constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

/// SplitMix64: the reference generator used to seed xoshiro.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) : state_(seed) {}
  constexpr std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    return splitmix64_mix(state_);
  }

 private:
  std::uint64_t state_;
};

/// xoshiro256**, the reference algorithm (prng.di.unimi.it/xoshiro256starstar.c).
class Xoshiro256StarStar {
 public:
  /// State filled from four consecutive SplitMix64 outputs, as the authors recommend (never
  /// all zero: SplitMix64's outputs are distinct).
  explicit constexpr Xoshiro256StarStar(std::uint64_t seed) {
    SplitMix64 sm(seed);
    for (auto& word : s_) {
      word = sm.next();
    }
  }
  /// Explicit state (not all zero), for reference vectors.
  explicit constexpr Xoshiro256StarStar(const std::array<std::uint64_t, 4>& state) {
    for (std::size_t i = 0; i < 4; ++i) {
      s_[i] = state[i];
    }
  }

  constexpr std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::uint64_t s_[4] = {};
};

/// Stream identifiers of the simulator. Values are part of the reproducibility contract:
/// never renumber one; add new ones with new values. The runner's own streams start at
/// kRunnerFirst.
enum class StreamId : std::uint64_t {
  kDtgFixedBias = 0x0101,  ///< per-run draw of the DTG fixed bias (when enabled)
  kDtgBiasDrift = 0x0102,  ///< DTG Gauss-Markov in-run bias (initial draw and driving noise)
  kDtgRateNoise = 0x0103,  ///< DTG white rate noise (angle random walk)
  kInsRateFixedBias = 0x0201,
  kInsRateBiasDrift = 0x0202,
  kInsRateNoise = 0x0203,
  kInsEulerError = 0x0204,   ///< INS roll, pitch, heading errors (white or Gauss-Markov)
  kInsHeadingWalk = 0x0205,  ///< INS heading random walk
  kInsDelayJitter = 0x0206,  ///< INS undisclosed delay's jitter
  kEncoderNoise = 0x0301,    ///< psi_t, psi_m, theta_m encoder noise
  kRunnerFirst = 0x1000,     ///< first identifier free for the closed-loop runner
};

/// One random stream: xoshiro256** keyed by (seed, stream id), uniform and normal draws.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream_id) : gen_(stream_key(seed, stream_id)) {}
  Rng(std::uint64_t seed, StreamId stream) : Rng(seed, static_cast<std::uint64_t>(stream)) {}

  /// The generator seed of stream (seed, stream_id): both words go through the SplitMix64
  /// mixer, with different offsets so that (a, b) and (b, a) give different streams.
  [[nodiscard]] static constexpr std::uint64_t stream_key(std::uint64_t seed,
                                                          std::uint64_t stream_id) {
    return splitmix64_mix(splitmix64_mix(seed + 0x632BE59BD9B4E019ULL) ^
                          (stream_id * 0x9E3779B97F4A7C15ULL + 0xD1B54A32D192ED03ULL));
  }

  [[nodiscard]] std::uint64_t next_u64() { return gen_.next(); }

  /// Uniform in [0, 1) with 53 random bits.
  [[nodiscard]] double uniform() { return static_cast<double>(gen_.next() >> 11U) * 0x1.0p-53; }

  /// Standard normal N(0, 1), Marsaglia's polar method. Draws come in pairs; the second of a
  /// pair is kept for the next call.
  [[nodiscard]] double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

 private:
  Xoshiro256StarStar gen_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace gimbal::sim
