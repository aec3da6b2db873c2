// A small seeded truth for the FusionEstimator tests: the vehicle rocks and the joints swing
// (sinusoids) (so the encoder angles change inside a step), the gyros
// carry a constant bias and white noise, the INS Euler angles white noise. Test-only (it
// allocates its record of the INS messages).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "gimbal/estimator/rotation.hpp"
#include "gimbal/firmware/estimation/fusion_estimator.hpp"

namespace gimbal::fw::testing {

inline constexpr std::uint64_t kPeriod_ns = 5'000'000;
inline constexpr double kPeriod_s = 0.005;

inline est::EkfConfig ekf_config() {
  est::EkfConfig c;
  c.earth_rate_enabled = false;
  return c;
}

struct StepInput {
  std::uint64_t t_ns = 0;
  est::RateIncrement inc{};
  est::JointAngles enc{};  ///< at t_ns
  InsAttitude ins{};       ///< valid at t_ns
};

class Sim {
 public:
  explicit Sim(std::uint64_t seed,
               const est::Vec3& bias_rad_s = est::Vec3(1.0, 80.0, -60.0) * est::units::kDegPerHour)
      : rng_(seed), bias_(bias_rad_s) {
    ins_.push_back(ins_now());
  }

  [[nodiscard]] std::uint64_t t_ns(int k) const {
    return static_cast<std::uint64_t>(k) * kPeriod_ns;
  }
  [[nodiscard]] est::JointAngles enc() const { return joints(t_s()); }
  [[nodiscard]] InsAttitude ins_at_step(int k) const { return ins_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const est::Vec3& bias() const { return bias_; }
  [[nodiscard]] est::Mat3 C_n_m() const { return C_n_m_at(t_s()); }
  [[nodiscard]] InsAttitude ins_now() {
    const est::Vec3 e = est::euler_from_C_n_b(C_n_b(t_s()));
    const est::Vec3 s = ekf_config().ins_euler_sigma_rad;
    return {e.x() + s.x() * normal_(rng_), e.y() + s.y() * normal_(rng_),
            e.z() + s.z() * normal_(rng_)};
  }

  /// Advances one period; the increment is the exact rotation of m plus T b dt and noise.
  StepInput step() {
    const double t0 = t_s();
    est::Vec3 dtheta = est::Vec3::Zero();
    constexpr int kSub = 5;
    for (int i = 0; i < kSub; ++i) {
      const double a = t0 + kPeriod_s * i / kSub;
      const double b = t0 + kPeriod_s * (i + 1) / kSub;
      dtheta += est::log_so3(C_n_m_at(a).transpose() * C_n_m_at(b));
    }
    ++k_;
    const est::JointAngles j = joints(t_s());
    est::Mat3 t = est::Mat3::Identity();
    t(0, 2) = -std::tan(j.theta_m_rad);
    const est::Vec3 arw = ekf_config().arw_rad_sqrt_s;
    est::Vec3 noise;
    for (int i = 0; i < 3; ++i) {
      noise(i) = arw(i) * std::sqrt(kPeriod_s) * normal_(rng_);
    }
    StepInput out;
    out.t_ns = t_ns(k_);
    out.inc = {dtheta + t * (bias_ * kPeriod_s + noise), kPeriod_s, j.theta_m_rad};
    out.enc = j;
    out.ins = ins_now();
    ins_.push_back(out.ins);
    return out;
  }

 private:
  [[nodiscard]] double t_s() const { return static_cast<double>(k_) * kPeriod_s; }
  // The vehicle rocks and the joints swing (small sinusoids), so every rate changes in time.
  static est::Mat3 C_n_b(double t) {
    return est::C_n_b_from_euler(0.05, -0.03, 0.8) *
           est::exp_so3(est::Vec3(0.05, 0.03, 0.1) * std::sin(0.4 * t));
  }
  static est::JointAngles joints(double t) {
    return {0.2 + 0.1 * std::sin(0.5 * t), -0.3 + 0.2 * std::sin(0.3 * t),
            0.4 + 0.1 * std::sin(0.7 * t)};
  }
  static est::Mat3 C_n_m_at(double t) { return C_n_b(t) * est::C_b_m(joints(t)); }

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  est::Vec3 bias_;
  int k_ = 0;
  std::vector<InsAttitude> ins_;
};

inline FusionEstimator make(bool compensation, std::uint32_t history_steps = 32) {
  FusionEstimator f;
  FusionConfig c;
  c.latency_compensation = compensation;
  c.history_steps = history_steps;
  c.step_period_ns = kPeriod_ns;
  EXPECT_TRUE(f.configure(ekf_config(), c).has_value());
  return f;
}

inline est::AttitudeBiasEkf make_ekf() {
  est::AttitudeBiasEkf e;
  EXPECT_EQ(e.configure(ekf_config()), est::EkfStatus::kOk);
  return e;
}

inline void align(Sim& sim, FusionEstimator& f) {
  ASSERT_EQ(f.align(0, sim.ins_at_step(0), sim.enc()), est::EkfStatus::kOk);
}

inline void align_both(Sim& sim, FusionEstimator& f, est::AttitudeBiasEkf& ref) {
  align(sim, f);
  const InsAttitude a = sim.ins_at_step(0);
  ASSERT_EQ(ref.initialize({a.roll_rad, a.pitch_rad, a.heading_rad, sim.enc()}),
            est::EkfStatus::kOk);
}

}  // namespace gimbal::fw::testing
