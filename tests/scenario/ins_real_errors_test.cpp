// The real INS's error models of [sensors.ins] (issue 17, deliverable 1; docs/config.md): a
// heading random walk, a Schuler oscillation of roll and pitch, a mounting misalignment, a
// delay the firmware is not told, and a Gauss-Markov time constant per angle. Each is off by
// default and is checked here on a noiseless INS, alone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "gimbal/estimator/rotation.hpp"
#include "gimbal/scenario/config.hpp"
#include "gimbal/scenario/setup.hpp"
#include "noiseless_ins.hpp"

namespace gimbal::sim {
namespace {

using est::units::kDeg;

TEST(InsRealErrors, HeadingRandomWalkStartsAtZeroAndStepsBySigmaSqrtPeriod) {
  InsConfig c = test::noiseless_ins();
  c.heading_random_walk_rad_sqrt_s = 0.5 * est::units::kDegPerSqrtHour;
  InsModel ins(c, 3);
  const MotionSample still;
  constexpr int kN = 40000;
  std::vector<double> h;
  for (int i = 0; i < kN; ++i) {
    const InsSample m = ins.measure(still, 0.0);
    h.push_back(m.yaw_rad);
    EXPECT_EQ(m.roll_rad, 0.0);
    EXPECT_EQ(m.pitch_rad, 0.0);
  }
  EXPECT_EQ(h.front(), 0.0);
  double sum_sq = 0.0;
  for (std::size_t k = 1; k < h.size(); ++k) {
    sum_sq += (h[k] - h[k - 1]) * (h[k] - h[k - 1]);
  }
  const double step = c.heading_random_walk_rad_sqrt_s * std::sqrt(0.01);
  EXPECT_NEAR(std::sqrt(sum_sq / (kN - 1)) / step, 1.0, 0.02);
}

TEST(InsRealErrors, SchulerOscillationIsOf84MinutesOnRollAndPitchAQuarterApart) {
  InsConfig c = test::noiseless_ins();
  c.schuler_amplitude_rad = 0.02 * kDeg;
  c.schuler_phase_rad = 30.0 * kDeg;
  InsModel ins(c, 1);
  const double period_s = 2.0 * std::numbers::pi / 1.2409e-3;
  EXPECT_NEAR(period_s / 60.0, 84.4, 0.1);
  for (double t : {0.0, 600.0, 1266.0, 2532.0, period_s}) {
    MotionSample at;
    at.t_s = t;
    const InsSample m = ins.measure(at, t);
    const double phase = 2.0 * std::numbers::pi * t / period_s + c.schuler_phase_rad;
    EXPECT_NEAR(m.roll_rad, c.schuler_amplitude_rad * std::sin(phase), 1e-15) << t;
    EXPECT_NEAR(m.pitch_rad, c.schuler_amplitude_rad * std::cos(phase), 1e-15) << t;
    EXPECT_EQ(m.yaw_rad, 0.0);
  }
}

TEST(InsRealErrors, AMisalignedMountMeasuresItsOwnFrame) {
  // Yawed 0.5 deg on the hull: the INS reads a heading 0.5 deg more, and a body roll rate
  // partly on its own y axis (its x axis is 0.5 deg to the right of the body's).
  InsConfig c = test::noiseless_ins();
  const double d = 0.5 * kDeg;
  c.mount_misalignment_rad = Eigen::Vector3d(0.0, 0.0, d);
  InsModel ins(c, 1);
  MotionSample s;
  s.w_b_0_b_rad_s = Eigen::Vector3d(0.1, 0.0, 0.0);
  const InsSample m = ins.measure(s, 0.0);
  EXPECT_NEAR(m.yaw_rad, d, 1e-15);
  EXPECT_NEAR(m.roll_rad, 0.0, 1e-15);
  EXPECT_NEAR(m.w_b_0_b_rad_s.x(), 0.1 * std::cos(d), 1e-15);
  EXPECT_NEAR(m.w_b_0_b_rad_s.y(), -0.1 * std::sin(d), 1e-15);
  // Rolled 0.3 deg about x_b on a pitched hull: the Euler angles of C_n_b R1(0.3 deg).
  c.mount_misalignment_rad = Eigen::Vector3d(0.3 * kDeg, 0.0, 0.0);
  InsModel rolled(c, 1);
  MotionSample p;
  p.pitch.angle_rad = 10.0 * kDeg;
  p.C_n_b = est::C_n_b_from_euler(0.0, p.pitch.angle_rad, 0.0);
  const InsSample r = rolled.measure(p, 0.0);
  EXPECT_NEAR(r.roll_rad, 0.3 * kDeg, 1e-12);
  EXPECT_NEAR(r.pitch_rad, 10.0 * kDeg, 1e-12);
  EXPECT_NEAR(r.yaw_rad, 0.0, 1e-12);
}

TEST(InsRealErrors, AnUndisclosedDelayIsInTheTruthNotInTheTimeStamps) {
  InsConfig c = test::noiseless_ins();
  c.latency_s = 0.01;
  c.undisclosed_delay_s = 0.02;
  c.delay_jitter_s = 0.004;
  InsModel ins(c, 5);
  const VehicleMotion motion(paper_motion(), true, 39.9 * kDeg);
  double sum = 0.0;
  double lo = 1.0;
  double hi = 0.0;
  int n = 0;
  for (int tick = 0; tick < 20000; ++tick) {
    const double now = tick / 2000.0;
    const std::optional<InsSample> m = ins.poll(now, motion);
    if (!m) {
      continue;
    }
    ++n;
    EXPECT_NEAR(m->validity_time_s, now - c.latency_s, 1e-12);  // what it says
    const double hidden = ins.last_hidden_delay_s();
    const MotionSample truth = motion.sample(now - c.latency_s - hidden);  // what it carries
    EXPECT_DOUBLE_EQ(m->roll_rad, truth.roll.angle_rad);
    EXPECT_DOUBLE_EQ(m->pitch_rad, truth.pitch.angle_rad);
    sum += hidden;
    lo = std::min(lo, hidden);
    hi = std::max(hi, hidden);
  }
  ASSERT_GT(n, 900);
  EXPECT_GE(lo, 0.02);
  EXPECT_LT(hi, 0.024);
  EXPECT_NEAR(sum / n, 0.022, 0.0002);  // uniform jitter: its mean is half of it
}

// Heading at 300 s, roll and pitch at euler_tau_s = 30: each angle's process is the one a
// single time constant of its own gives, draw for draw (the three share their stream in a
// fixed order), and the two differ.
TEST(InsRealErrors, EachAngleMayHaveItsOwnGaussMarkovTimeConstant) {
  InsConfig c = test::noiseless_ins();
  c.euler_sigma_rad = Eigen::Vector3d(0.05, 0.05, 0.2) * kDeg;
  c.euler_error_model = InsEulerErrorModel::kGaussMarkov;
  c.euler_tau_s = 30.0;
  InsConfig per_axis = c;
  per_axis.euler_tau_axis_s = Eigen::Vector3d(0.0, 0.0, 300.0);
  InsConfig slow = c;
  slow.euler_tau_s = 300.0;
  InsModel mixed(per_axis, 2);
  InsModel fast_all(c, 2);
  InsModel slow_all(slow, 2);
  const MotionSample still;
  double heading_apart = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const InsSample m = mixed.measure(still, 0.0);
    const InsSample f = fast_all.measure(still, 0.0);
    const InsSample w = slow_all.measure(still, 0.0);
    ASSERT_EQ(m.roll_rad, f.roll_rad) << i;
    ASSERT_EQ(m.pitch_rad, f.pitch_rad) << i;
    ASSERT_EQ(m.yaw_rad, w.yaw_rad) << i;
    heading_apart = std::max(heading_apart, std::abs(w.yaw_rad - f.yaw_rad));
  }
  EXPECT_GT(heading_apart, 0.01 * kDeg);
}

TEST(InsRealErrors, TheNewKeysAreReadAndRangeChecked) {
  auto ok = load_config_string(
      "[sensors.ins]\nheading_random_walk_deg_sqrt_h = 0.5\nschuler_amplitude_deg = 0.02\n"
      "schuler_phase_deg = 30.0\nmount_misalignment_deg = [0.1, -0.2, 0.3]\n"
      "undisclosed_delay_s = 0.02\ndelay_jitter_s = 0.005\neuler_tau_axis_s = [30.0, 30.0, "
      "300.0]\n",
      "ins.toml");
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_NEAR(ok->sensors.ins.mount_misalignment_rad.y(), -0.2 * kDeg, 1e-15);
  EXPECT_EQ(ok->sensors.ins.undisclosed_delay_s, 0.02);
  for (const char* bad :
       {"mount_misalignment_deg = [20.0, 0.0, 0.0]", "undisclosed_delay_s = -0.01",
        "delay_jitter_s = 0.5", "schuler_amplitude_deg = nan",
        "heading_random_walk_deg_sqrt_h = -1.0", "euler_tau_axis_s = [0.0, -1.0, 0.0]"}) {
    auto r = load_config_string(std::string("[sensors.ins]\n") + bad + "\n", "ins.toml");
    EXPECT_FALSE(r.has_value()) << bad;
  }
}

}  // namespace
}  // namespace gimbal::sim
