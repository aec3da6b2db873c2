// TelemetryPublisher: the nine GMB_Tlm* frames and the four GMB_Est* frames go onto a
// simulated CAN bus and decode, on the host's side, to the values they were given; frames the
// bus refuses are counted.
#include "gimbal/firmware/telemetry/telemetry_publisher.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>
#include <type_traits>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/estimator/attitude_measurement.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;
using est::units::kDegPerHour;

// One flag type from the health monitor to the wire: the publisher assigns it whole.
static_assert(std::is_same_v<HealthFlags, can::StatusFlags>,
              "HealthFlags must be the GMB_TlmStatus flag type, not a copy of it");

constexpr double kPi = std::numbers::pi;
constexpr double kTlmAngleLsb = 2.0 * kPi / 65536.0;
constexpr double kTlmRateLsb = kPi / 180.0 / 128.0;

class TelemetryPublisherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(gimbal_node.attached());
    ASSERT_TRUE(host_node.attached());
    est::EkfConfig c;
    c.earth_rate_enabled = false;
    c.bias_prior_rad_s = est::Vec3(10.0, 150.0, 120.0) * kDegPerHour;
    ASSERT_EQ(ekf.configure(c), est::EkfStatus::kOk);
    const est::JointAngles j{0.1, -0.2, 0.3};
    ASSERT_EQ(ekf.initialize({0.05, -0.03, 0.8, j}), est::EkfStatus::kOk);
    // Gyros reading a bias while the INS sees the sight still: the bias estimate grows.
    est::RateIncrement inc;
    inc.dtheta_m_rad = est::Vec3(5.0, -80.0, 60.0) * kDegPerHour * 0.005;
    inc.dt_s = 0.005;
    inc.theta_m_rad = j.theta_m_rad;
    for (int k = 0; k < 200; ++k) {
      ASSERT_EQ(ekf.propagate(inc), est::EkfStatus::kOk);
      ASSERT_TRUE(ekf.update({0.05, -0.03, 0.8, j}).accepted);
    }
    ASSERT_GT(ekf.bias_rad_s().cwiseAbs().minCoeff(), 0.5 * kDegPerHour);  // 25 LSB
  }

  /// Everything the host node received, into the host receiver; the frame count.
  std::size_t drain() { return can::drain(host_node, host_rx, 64); }

  TelemetrySnapshot snapshot() {
    TelemetrySnapshot s;
    s.ekf = &ekf;
    s.health = &health;
    s.inner_exec = &inner_exec;
    s.estimator_exec = &est_exec;
    s.lateness = &lateness;
    return s;
  }

  sim::can::ManualClock clock;
  sim::can::SimCanWire wire{clock};
  sim::can::SimCanNode gimbal_node{wire, 64};
  sim::can::SimCanNode host_node{wire, 64};
  can::HostReceiver host_rx;
  TelemetryPublisher publisher;
  est::AttitudeBiasEkf ekf;
  HealthCounters health{};
  TimingStats inner_exec{};
  TimingStats est_exec{};
  TimingStats lateness{};
};

TEST_F(TelemetryPublisherTest, PublishSendsNineFramesThatDecodeToTheSnapshot) {
  TelemetrySnapshot s = snapshot();
  s.encoders = {2.0 * kPi + 0.5, -2.0 * kPi - 1.0, 0.7};  // continuous angles, several turns
  s.psi_t_rate_rad_s = 0.11;
  s.joint_rates = {.psi_m_rad_s = -0.22, .theta_m_rad_s = 0.33};
  s.mode = 3;
  s.flags.ins_silent = true;
  s.flags.dtg_fault = true;
  s.flags.overrun = true;
  s.flags.torque_sat_el = true;
  s.flags.est_divergence = true;
  s.flags.cmd_rejected = true;
  s.flags.encoder_unreferenced = true;
  s.aligned = true;
  s.earth_fixed = true;
  s.last_cmd_result = 2;
  s.commands_rejected = 300;  // modulo 256: 44
  s.uptime_ns = 12'700'000'000;
  health.dtg_fault_events = 5;
  health.encoder_fault_events = 7;
  health.bus_off_events = 258;  // modulo 256: 2
  s.ins_rejects = 9;
  s.can_rx_rejects = 511;  // 255
  s.overruns = 1;
  inner_exec.add(120'000);
  inner_exec.add(80'000);
  est_exec.add(400'000);
  lateness.add(30'000);
  lateness.add(10'000);

  publisher.publish(gimbal_node, s);
  EXPECT_EQ(publisher.counters().tx_frames, 9U);
  EXPECT_EQ(publisher.counters().tx_failures, 0U);
  ASSERT_EQ(drain(), 9U);
  EXPECT_EQ(host_rx.counters().rejected(), 0U);
  EXPECT_EQ(host_rx.counters().accepted, 9U);

  const est::Vec3 euler = est::euler_from_C_n_b(ekf.C_n_m());
  const auto& att = host_rx.latest<can::TlmAttitude>();
  ASSERT_TRUE(att.valid);
  EXPECT_NEAR(att.value.roll_rad, euler.x(), kTlmAngleLsb);
  EXPECT_NEAR(att.value.pitch_rad, euler.y(), kTlmAngleLsb);
  EXPECT_NEAR(att.value.yaw_rad, euler.z(), kTlmAngleLsb);

  const double bias_lsb = 0.02 * kDegPerHour;
  const auto& bias = host_rx.latest<can::TlmBias>();
  ASSERT_TRUE(bias.valid);
  EXPECT_NEAR(bias.value.bx_rad_s, ekf.bias_rad_s().x(), bias_lsb);
  EXPECT_NEAR(bias.value.by_rad_s, ekf.bias_rad_s().y(), bias_lsb);
  EXPECT_NEAR(bias.value.bz_rad_s, ekf.bias_rad_s().z(), bias_lsb);
  const auto& bias_std = host_rx.latest<can::TlmBiasStd>();
  ASSERT_TRUE(bias_std.valid);
  const double std_lsb = 0.01 * kDegPerHour;
  EXPECT_NEAR(bias_std.value.bx_std_rad_s, ekf.bias_sigma_rad_s().x(), std_lsb);
  EXPECT_NEAR(bias_std.value.by_std_rad_s, ekf.bias_sigma_rad_s().y(), std_lsb);
  EXPECT_NEAR(bias_std.value.bz_std_rad_s, ekf.bias_sigma_rad_s().z(), std_lsb);

  const auto& joints = host_rx.latest<can::TlmJoints>();
  ASSERT_TRUE(joints.valid);
  EXPECT_NEAR(joints.value.psi_t_rad, 0.5, kTlmAngleLsb);
  EXPECT_NEAR(joints.value.psi_m_rad, -1.0, kTlmAngleLsb);
  EXPECT_NEAR(joints.value.theta_m_rad, 0.7, kTlmAngleLsb);
  for (const double a : {joints.value.psi_t_rad, joints.value.psi_m_rad}) {
    EXPECT_GE(a, -kPi);
    EXPECT_LT(a, kPi);
  }

  const auto& rates = host_rx.latest<can::TlmJointRates>();
  ASSERT_TRUE(rates.valid);
  EXPECT_NEAR(rates.value.psi_t_rate_rad_s, 0.11, kTlmRateLsb);
  EXPECT_NEAR(rates.value.psi_m_rate_rad_s, -0.22, kTlmRateLsb);
  EXPECT_NEAR(rates.value.theta_m_rate_rad_s, 0.33, kTlmRateLsb);

  const auto& st = host_rx.latest<can::TlmStatus>();
  ASSERT_TRUE(st.valid);
  EXPECT_EQ(st.value.mode, 3U);
  EXPECT_TRUE(st.value.health.ins_silent);
  EXPECT_FALSE(st.value.health.ins_invalid);
  EXPECT_TRUE(st.value.health.dtg_fault);
  EXPECT_FALSE(st.value.health.encoder_fault);
  EXPECT_TRUE(st.value.health.encoder_unreferenced);
  EXPECT_TRUE(st.value.health.overrun);
  EXPECT_FALSE(st.value.health.can_bus_off);
  EXPECT_FALSE(st.value.health.torque_sat_az);
  EXPECT_TRUE(st.value.health.torque_sat_el);
  EXPECT_TRUE(st.value.health.est_divergence);
  EXPECT_FALSE(st.value.health.can_rx_errors);
  EXPECT_TRUE(st.value.health.cmd_rejected);
  EXPECT_EQ(st.value.health, s.flags);  // every flag, the set ones and the clear ones
  EXPECT_TRUE(st.value.aligned);
  EXPECT_FALSE(st.value.hold_active);
  EXPECT_TRUE(st.value.earth_fixed);
  EXPECT_EQ(st.value.last_cmd_result, 2U);
  EXPECT_EQ(st.value.cmd_reject_count, 44U);
  EXPECT_EQ(st.value.uptime_s, 12U);

  const auto& faults = host_rx.latest<can::TlmFaults>();
  ASSERT_TRUE(faults.valid);
  EXPECT_EQ(faults.value.dtg_faults, 5U);
  EXPECT_EQ(faults.value.encoder_faults, 7U);
  EXPECT_EQ(faults.value.ins_rejects, 9U);
  EXPECT_EQ(faults.value.can_rx_rejects, 255U);
  EXPECT_EQ(faults.value.overruns, 1U);
  EXPECT_EQ(faults.value.bus_off_events, 2U);

  const auto& timing = host_rx.latest<can::TlmTiming>();
  ASSERT_TRUE(timing.valid);
  EXPECT_NEAR(timing.value.inner_exec_max_s, 120e-6, 0.1e-6);
  EXPECT_NEAR(timing.value.inner_late_max_s, 30e-6, 1e-6);
  EXPECT_NEAR(timing.value.est_exec_max_s, 400e-6, 0.1e-6);
  const auto& mean = host_rx.latest<can::TlmTimingMean>();
  ASSERT_TRUE(mean.valid);
  EXPECT_NEAR(mean.value.inner_exec_mean_s, 100e-6, 0.1e-6);
  EXPECT_NEAR(mean.value.inner_late_mean_s, 20e-6, 1e-6);
  EXPECT_NEAR(mean.value.est_exec_mean_s, 400e-6, 0.1e-6);
}

TEST_F(TelemetryPublisherTest, StatusFlagsAndUptimeWrap) {
  TelemetrySnapshot s = snapshot();
  s.mode = 5;
  s.flags.ins_invalid = true;
  s.flags.encoder_fault = true;
  s.flags.can_bus_off = true;
  s.flags.torque_sat_az = true;
  s.flags.can_rx_errors = true;
  s.hold_active = true;
  s.uptime_ns = ((1ULL << 20) + 5ULL) * 1'000'000'000ULL + 999'999'999ULL;  // 20-bit seconds
  publisher.publish(gimbal_node, s);
  ASSERT_EQ(drain(), 9U);
  const auto& st = host_rx.latest<can::TlmStatus>();
  ASSERT_TRUE(st.valid);
  EXPECT_EQ(st.value.mode, 5U);
  EXPECT_FALSE(st.value.health.ins_silent);
  EXPECT_TRUE(st.value.health.ins_invalid);
  EXPECT_FALSE(st.value.health.dtg_fault);
  EXPECT_TRUE(st.value.health.encoder_fault);
  EXPECT_TRUE(st.value.health.can_bus_off);
  EXPECT_TRUE(st.value.health.torque_sat_az);
  EXPECT_FALSE(st.value.health.torque_sat_el);
  EXPECT_TRUE(st.value.health.can_rx_errors);
  EXPECT_EQ(st.value.health, s.flags);
  EXPECT_FALSE(st.value.aligned);
  EXPECT_TRUE(st.value.hold_active);
  EXPECT_FALSE(st.value.earth_fixed);
  EXPECT_EQ(st.value.uptime_s, 5U);

  publisher.publish(gimbal_node, s);  // a second set: the E2E counters advance
  ASSERT_EQ(drain(), 9U);
  EXPECT_EQ(host_rx.counters().rejected(), 0U);
  EXPECT_EQ(host_rx.latest<can::TlmStatus>().updates, 2U);
  EXPECT_EQ(publisher.counters().tx_frames, 18U);
}

TEST_F(TelemetryPublisherTest, EstimatorInputsSendTheFourEstFrames) {
  EstimatorInputs in;
  in.step = 37;                                               // modulo 16: 5
  in.step_ns = ((1ULL << 32) + 1'234ULL) * 1000ULL + 999ULL;  // us modulo 2^32: 1234
  in.increment.dtheta_m_rad = est::Vec3(0.5, 1e-4, -2e-4);
  in.increment.dt_s = 0.0049996;  // rounds to 5000 us (a truncation would give 4999)
  in.encoders = {-2.0 * kPi + 0.25, 4.0 * kPi - 0.5, -0.6};
  in.fused = true;
  in.fix_validity_ns = 7'000'123'456;
  in.fix_rx_ns = in.fix_validity_ns + 3'500'000;

  publisher.publish_estimator_inputs(gimbal_node, in);
  EXPECT_EQ(publisher.counters().tx_frames, 4U);
  EXPECT_EQ(publisher.counters().tx_failures, 0U);
  ASSERT_EQ(drain(), 4U);
  EXPECT_EQ(host_rx.counters().rejected(), 0U);

  const double inc_lsb = 5e-6 * kPi / 180.0;
  const auto& dtg = host_rx.latest<can::EstDtg>();
  ASSERT_TRUE(dtg.valid);
  EXPECT_EQ(dtg.value.step, 5U);
  EXPECT_NEAR(dtg.value.dtheta_q_rad, 1e-4, inc_lsb);
  EXPECT_NEAR(dtg.value.dtheta_r_rad, -2e-4, inc_lsb);

  const auto& enc = host_rx.latest<can::EstEncoders>();
  ASSERT_TRUE(enc.valid);
  EXPECT_EQ(enc.value.step, 5U);
  EXPECT_NEAR(enc.value.psi_t_rad, 0.25, kTlmAngleLsb);
  EXPECT_NEAR(enc.value.psi_m_rad, -0.5, kTlmAngleLsb);
  EXPECT_NEAR(enc.value.theta_m_rad, -0.6, kTlmAngleLsb);

  const auto& time = host_rx.latest<can::EstTime>();
  ASSERT_TRUE(time.valid);
  EXPECT_EQ(time.value.step, 5U);
  EXPECT_EQ(time.value.step_time_us, 1'234U);
  EXPECT_EQ(time.value.step_dt_us, 5'000U);

  const auto& ins = host_rx.latest<can::EstIns>();
  ASSERT_TRUE(ins.valid);
  EXPECT_EQ(ins.value.step, 5U);
  EXPECT_EQ(ins.value.ins_valid_time_us, 7'000'123U);
  EXPECT_TRUE(ins.value.ins_fused);
  EXPECT_NEAR(ins.value.ins_rx_latency_s, 3.5e-3, 2e-6);
}

TEST_F(TelemetryPublisherTest, EstimatorInputsLatencyIsZeroForAReceiveBeforeValidity) {
  EstimatorInputs in;
  in.step = 16;                   // modulo 16: 0
  in.increment.dt_s = 0.0050004;  // rounds to 5000 us
  in.fused = false;
  in.fix_validity_ns = 9'000'000;
  in.fix_rx_ns = 8'000'000;
  publisher.publish_estimator_inputs(gimbal_node, in);
  ASSERT_EQ(drain(), 4U);
  const auto& ins = host_rx.latest<can::EstIns>();
  ASSERT_TRUE(ins.valid);
  EXPECT_EQ(ins.value.step, 0U);
  EXPECT_FALSE(ins.value.ins_fused);
  EXPECT_EQ(ins.value.ins_rx_latency_s, 0.0);
  EXPECT_EQ(ins.value.ins_valid_time_us, 9'000U);
  EXPECT_EQ(host_rx.latest<can::EstTime>().value.step_dt_us, 5'000U);
}

TEST_F(TelemetryPublisherTest, FramesTheBusRefusesAreCountedAsTxFailures) {
  gimbal_node.force_bus_off(1'000'000'000);  // bus-off: send() refuses every frame
  const TelemetrySnapshot s = snapshot();
  publisher.publish(gimbal_node, s);
  EXPECT_EQ(publisher.counters().tx_frames, 0U);
  EXPECT_EQ(publisher.counters().tx_failures, 9U);
  publisher.publish_estimator_inputs(gimbal_node, EstimatorInputs{});
  EXPECT_EQ(publisher.counters().tx_failures, 13U);
  EXPECT_EQ(drain(), 0U);

  publisher.reset_counters();
  EXPECT_EQ(publisher.counters().tx_failures, 0U);
  EXPECT_EQ(publisher.counters().tx_frames, 0U);
}

}  // namespace
}  // namespace gimbal::fw
