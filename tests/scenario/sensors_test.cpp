// DTG, INS and encoder models: what each measurement carries, timing, streams.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/config.hpp"
#include "gimbal/scenario/setup.hpp"
#include "noiseless_ins.hpp"

namespace gimbal::sim {
namespace {

using est::units::kDeg;
using est::units::kDegPerHour;

constexpr double kDt = 1.0 / 2000.0;

TEST(DtgModel, DefaultsAreThePapersErrors) {
  const DtgConfig c;
  EXPECT_DOUBLE_EQ(c.fixed_bias_rad_s.x() / kDegPerHour, 100.0);
  EXPECT_DOUBLE_EQ(c.fixed_bias_rad_s.y() / kDegPerHour, 100.0);
  EXPECT_DOUBLE_EQ(c.bias_instability_rad_s / kDegPerHour, 30.0);
  EXPECT_DOUBLE_EQ(c.bias_instability_tau_s, 100.0);
  EXPECT_DOUBLE_EQ(c.arw_rad_sqrt_s / est::units::kDegPerSqrtHour, 0.15);
}

TEST(DtgModel, MeasuresTheTrueRateOfAxesYAndZPlusTheFixedBiasWhenNoiseIsOff) {
  DtgConfig c;
  c.bias_instability_rad_s = 0.0;
  c.arw_rad_sqrt_s = 0.0;
  DtgModel dtg(c, kDt, 1);
  const Eigen::Vector3d w(0.3, -0.02, 0.05);
  const DtgReading r = dtg.measure(w);
  EXPECT_DOUBLE_EQ(r.q_m_rad_s, w.y() + c.fixed_bias_rad_s.x());
  EXPECT_DOUBLE_EQ(r.r_m_rad_s, w.z() + c.fixed_bias_rad_s.y());
  EXPECT_EQ(dtg.true_bias_rad_s(), c.fixed_bias_rad_s);
}

TEST(DtgModel, TrueBiasIsWhatTheMeasurementCarries) {
  DtgConfig c;
  c.arw_rad_sqrt_s = 0.0;
  c.bias_instability_tau_s = 0.01;  // fast drift, so consecutive biases differ
  DtgModel dtg(c, kDt, 2);
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  for (int i = 0; i < 100; ++i) {
    const DtgReading r = dtg.measure(Eigen::Vector3d::Zero());
    EXPECT_DOUBLE_EQ(r.q_m_rad_s, dtg.true_bias_rad_s().x());
    EXPECT_DOUBLE_EQ(r.r_m_rad_s, dtg.true_bias_rad_s().y());
    EXPECT_NE(dtg.true_bias_rad_s().x(), previous.x());
    previous = dtg.true_bias_rad_s();
  }
}

TEST(DtgModel, DrawnFixedBiasHasTheConfiguredSigma) {
  DtgConfig c;
  c.draw_fixed_bias = true;
  c.fixed_bias_sigma_rad_s = 50.0 * kDegPerHour;
  constexpr int kRuns = 4000;
  double s1 = 0.0;
  double s2 = 0.0;
  for (int seed = 0; seed < kRuns; ++seed) {
    const DtgModel dtg(c, kDt, static_cast<std::uint64_t>(seed));
    s1 += dtg.fixed_bias_rad_s().x();
    s2 += dtg.fixed_bias_rad_s().x() * dtg.fixed_bias_rad_s().x();
  }
  const double sigma = c.fixed_bias_sigma_rad_s;
  EXPECT_NEAR(s1 / kRuns / sigma, 0.0, 5.0 / std::sqrt(kRuns));
  EXPECT_NEAR(s2 / kRuns / (sigma * sigma), 1.0, 5.0 * std::sqrt(2.0 / kRuns));
}

TEST(DtgModel, NoiseDoesNotChangeWhenTheFixedBiasIsDrawnInstead) {
  DtgConfig fixed;
  DtgConfig drawn = fixed;
  drawn.draw_fixed_bias = true;
  DtgModel a(fixed, kDt, 5);
  DtgModel b(drawn, kDt, 5);
  for (int i = 0; i < 1000; ++i) {
    const double ea = a.measure(Eigen::Vector3d::Zero()).q_m_rad_s - a.fixed_bias_rad_s().x();
    const double eb = b.measure(Eigen::Vector3d::Zero()).q_m_rad_s - b.fixed_bias_rad_s().x();
    ASSERT_NEAR(ea, eb, 1e-18);
  }
}

TEST(DtgModel, AppliesScaleFactorErrorThenQuantization) {
  DtgConfig c;
  c.bias_instability_rad_s = 0.0;
  c.arw_rad_sqrt_s = 0.0;
  c.scale_factor_error = Eigen::Vector2d(1000e-6, -500e-6);
  c.quantization_rad_s = 1e-5;
  DtgModel dtg(c, kDt, 1);
  const Eigen::Vector3d w(0.0, 0.1234567, -0.2345678);
  const DtgReading r = dtg.measure(w);
  const double q = c.quantization_rad_s;
  EXPECT_DOUBLE_EQ(r.q_m_rad_s,
                   std::round(((1.0 + 1000e-6) * w.y() + c.fixed_bias_rad_s.x()) / q) * q);
  EXPECT_DOUBLE_EQ(r.r_m_rad_s,
                   std::round(((1.0 - 500e-6) * w.z() + c.fixed_bias_rad_s.y()) / q) * q);
}

using test::noiseless_ins;

TEST(InsModel, LatencyShiftsTheTruthByTheLatency) {
  InsConfig c = noiseless_ins();
  c.latency_s = 0.03;
  InsModel ins(c, 1);
  const VehicleMotion motion(paper_motion(), true, 39.9 * kDeg);
  int messages = 0;
  for (int tick = 0; tick < 2000; ++tick) {
    const double now = tick * kDt;
    const std::optional<InsSample> m = ins.poll(now, motion);
    if (!m) {
      continue;
    }
    ++messages;
    EXPECT_DOUBLE_EQ(m->receive_time_s, now);
    EXPECT_NEAR(m->validity_time_s, now - c.latency_s, 1e-12);
    const MotionSample then = motion.sample(now - c.latency_s);
    const MotionSample at_receipt = motion.sample(now);
    EXPECT_DOUBLE_EQ(m->roll_rad, then.roll.angle_rad);
    EXPECT_DOUBLE_EQ(m->pitch_rad, then.pitch.angle_rad);
    EXPECT_DOUBLE_EQ(m->yaw_rad, then.yaw.angle_rad);
    EXPECT_TRUE(m->w_b_0_b_rad_s.isApprox(then.w_b_0_b_rad_s, 1e-15));
    // The shift is visible: the motion moves by far more than rounding in 30 ms.
    EXPECT_GT(std::abs(m->roll_rad - at_receipt.roll.angle_rad), 1e-8);
  }
  EXPECT_EQ(messages, 97);  // 1 s at 100 Hz, the first arriving at 30 ms: 0.03 ... 0.99
}

TEST(InsModel, DeliversOneMessagePerPeriodOnThePollingGrid) {
  InsModel ins(noiseless_ins(), 1);
  const VehicleMotion motion(paper_motion(), false, 0.0);
  std::vector<double> receive;
  for (int tick = 0; tick < 2000; ++tick) {
    if (auto m = ins.poll(tick * kDt, motion)) {
      receive.push_back(m->receive_time_s);
      EXPECT_EQ(m->validity_time_s, m->receive_time_s);  // zero latency
    }
  }
  ASSERT_EQ(receive.size(), 100U);
  for (std::size_t k = 0; k < receive.size(); ++k) {
    EXPECT_NEAR(receive[k], 0.01 * static_cast<double>(k), 1e-12);
  }
}

TEST(InsModel, WhiteEulerErrorsHaveTheConfiguredSigmas) {
  InsModel ins(InsConfig{}, 8);
  const MotionSample still;
  constexpr int kN = 200000;
  Eigen::Vector3d s2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < kN; ++i) {
    const InsSample m = ins.measure(still, 0.0);
    s2 +=
        Eigen::Vector3d(m.roll_rad * m.roll_rad, m.pitch_rad * m.pitch_rad, m.yaw_rad * m.yaw_rad);
  }
  const Eigen::Vector3d sigma = InsConfig{}.euler_sigma_rad;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s2[i] / kN / (sigma[i] * sigma[i]), 1.0, 5.0 * std::sqrt(2.0 / kN)) << i;
  }
}

TEST(InsModel, RatesCarryTheFixedBiasPlusTheDriftItReports) {
  InsConfig c;
  c.rate_arw_rad_sqrt_s = 0.0;
  InsModel ins(c, 4);
  MotionSample truth;
  truth.w_b_0_b_rad_s = Eigen::Vector3d(0.01, -0.02, 0.03);
  for (int i = 0; i < 50; ++i) {
    const InsSample m = ins.measure(truth, 0.0);
    EXPECT_TRUE(
        (m.w_b_0_b_rad_s - truth.w_b_0_b_rad_s).isApprox(ins.true_rate_bias_rad_s(), 1e-12));
    // Fixed 1 deg/h plus a 1 deg/h RMS drift: within 6 sigma of 1 deg/h.
    EXPECT_LT((ins.true_rate_bias_rad_s() - c.rate_fixed_bias_rad_s).cwiseAbs().maxCoeff(),
              6.0 * c.rate_bias_instability_rad_s);
  }
}

TEST(EncoderModel, NoiseHasTheConfiguredSigmaOnEachJoint) {
  EncoderConfig c;
  c.sigma_rad = Eigen::Vector3d(0.05, 0.1, 0.02) * kDeg;
  EncoderModel enc(c, 6);
  const est::JointAngles truth{0.1, -0.2, 0.3};
  constexpr int kN = 100000;
  Eigen::Vector3d s2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < kN; ++i) {
    const est::JointAngles m = enc.measure(truth);
    const Eigen::Vector3d e(m.psi_t_rad - truth.psi_t_rad, m.psi_m_rad - truth.psi_m_rad,
                            m.theta_m_rad - truth.theta_m_rad);
    s2 += e.cwiseProduct(e);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s2[i] / kN / (c.sigma_rad[i] * c.sigma_rad[i]), 1.0, 5.0 * std::sqrt(2.0 / kN));
  }
}

TEST(EncoderModel, QuantizationRoundsToTheNearestCount) {
  EncoderConfig c;
  c.sigma_rad.setZero();
  c.counts_per_rev = {4096, 0, 1U << 20U};
  EncoderModel enc(c, 1);
  const double q0 = 2.0 * std::numbers::pi / 4096.0;
  const double q2 = 2.0 * std::numbers::pi / static_cast<double>(1U << 20U);
  for (int i = 0; i < 100; ++i) {
    const est::JointAngles truth{0.0123 * i - 0.6, 0.0071 * i, -0.0049 * i};
    const est::JointAngles m = enc.measure(truth);
    EXPECT_NEAR(std::remainder(m.psi_t_rad, q0), 0.0, 1e-12);
    EXPECT_LE(std::abs(m.psi_t_rad - truth.psi_t_rad), 0.5 * q0 + 1e-15);
    EXPECT_EQ(m.psi_m_rad, truth.psi_m_rad);  // not quantized
    EXPECT_NEAR(std::remainder(m.theta_m_rad, q2), 0.0, 1e-15);
    EXPECT_LE(std::abs(m.theta_m_rad - truth.theta_m_rad), 0.5 * q2 + 1e-15);
  }
}

TEST(SensorSuite, EachSensorsNoiseIsIndependentOfTheOtherSensors) {
  // Same seed; a different INS and encoder setup, and the other sensors used or not: the
  // DTG's readings are the same to the bit, and so are the encoders'.
  SimConfig a = default_config();
  SimConfig b = a;
  b.sensors.ins.rate_hz = 50.0;
  b.sensors.ins.euler_error_model = InsEulerErrorModel::kGaussMarkov;
  b.sensors.ins.draw_rate_fixed_bias = true;
  SensorSuite sa = make_sensors(a);
  SensorSuite sb = make_sensors(b);
  const VehicleMotion motion = make_vehicle_motion(a.scenario);
  for (int tick = 0; tick < 400; ++tick) {
    static_cast<void>(sb.ins.poll(tick * kDt, motion));  // only b uses its INS
    const Eigen::Vector3d w(0.0, 0.01, -0.01);
    const double qa = sa.dtg.measure(w).q_m_rad_s - sa.dtg.fixed_bias_rad_s().x();
    const double qb = sb.dtg.measure(w).q_m_rad_s - sb.dtg.fixed_bias_rad_s().x();
    ASSERT_EQ(qa, qb);
    const est::JointAngles j{0.1, 0.2, 0.3};
    ASSERT_EQ(sa.encoders.measure(j).theta_m_rad, sb.encoders.measure(j).theta_m_rad);
  }
}

}  // namespace
}  // namespace gimbal::sim
