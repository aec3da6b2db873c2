#include "gimbal/firmware/telemetry/telemetry_publisher.hpp"

#include <cmath>
#include <numbers>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {

namespace can = drivers::can;

namespace {

using est::wrap_pi;
using est::units::kNsPerS;
using est::units::kNsPerUs;
using est::units::kSPerNs;

std::uint32_t low_byte(std::uint64_t n) { return static_cast<std::uint32_t>(n & 0xFFU); }
std::uint32_t low_32(std::uint64_t n) { return static_cast<std::uint32_t>(n & 0xFFFFFFFFU); }

}  // namespace

void TelemetryPublisher::count(bool sent) {
  if (sent) {
    ++counters_.tx_frames;
  } else {
    ++counters_.tx_failures;
  }
}

template <class Msg>
void TelemetryPublisher::send(hal::CanBus& bus, const Msg& m) {
  count(bus.send(can::to_hal(transmitter_.template encode_next<Msg>(m))).has_value());
}

void TelemetryPublisher::publish_estimator_inputs(hal::CanBus& bus, const EstimatorInputs& in) {
  const std::uint32_t step = in.step % 16U;
  send(bus, can::EstDtg{.step = step,
                        .dtheta_q_rad = in.increment.dtheta_m_rad.y(),
                        .dtheta_r_rad = in.increment.dtheta_m_rad.z()});
  send(bus, can::EstEncoders{.step = step,
                             .psi_t_rad = wrap_pi(in.encoders.psi_t_rad),
                             .psi_m_rad = wrap_pi(in.encoders.psi_m_rad),
                             .theta_m_rad = in.encoders.theta_m_rad});
  send(bus, can::EstTime{
                .step = step,
                .step_time_us = low_32(in.step_ns / kNsPerUs),
                .step_dt_us = static_cast<std::uint32_t>(std::llround(in.increment.dt_s * 1e6))});
  const double latency_s = in.fix_rx_ns >= in.fix_validity_ns
                               ? static_cast<double>(in.fix_rx_ns - in.fix_validity_ns) * kSPerNs
                               : 0.0;
  send(bus, can::EstIns{.step = step,
                        .ins_valid_time_us = low_32(in.fix_validity_ns / kNsPerUs),
                        .ins_fused = in.fused,
                        .ins_rx_latency_s = latency_s});
}

void TelemetryPublisher::publish_tune_sample(hal::CanBus& bus, bool azimuth,
                                             const can::TuneSample& s, std::uint64_t tick_index) {
  const auto counter = static_cast<std::uint8_t>(tick_index % can::kCounterModulo);
  if (azimuth) {
    can::TuneSampleAz m;
    static_cast<can::TuneSample&>(m) = s;
    count(bus.send(can::to_hal(can::encode(m, counter))).has_value());
  } else {
    can::TuneSampleEl m;
    static_cast<can::TuneSample&>(m) = s;
    count(bus.send(can::to_hal(can::encode(m, counter))).has_value());
  }
}

void TelemetryPublisher::publish_param_response(hal::CanBus& bus, const can::ParamRsp& r) {
  send(bus, r);
}

void TelemetryPublisher::publish(hal::CanBus& bus, const TelemetrySnapshot& s) {
  const est::AttitudeBiasEkf& ekf = *s.ekf;
  const est::Vec3 euler = est::euler_from_C_n_b(ekf.C_n_m());
  send(bus, can::TlmAttitude{.roll_rad = euler.x(), .pitch_rad = euler.y(), .yaw_rad = euler.z()});
  const est::Vec3 b = ekf.bias_rad_s();
  send(bus, can::TlmBias{.bx_rad_s = b.x(), .by_rad_s = b.y(), .bz_rad_s = b.z()});
  const est::Vec3 bs = ekf.bias_sigma_rad_s();
  send(bus,
       can::TlmBiasStd{.bx_std_rad_s = bs.x(), .by_std_rad_s = bs.y(), .bz_std_rad_s = bs.z()});
  send(bus, can::TlmJoints{.psi_t_rad = wrap_pi(s.encoders.psi_t_rad),
                           .psi_m_rad = wrap_pi(s.encoders.psi_m_rad),
                           .theta_m_rad = s.encoders.theta_m_rad});
  send(bus, can::TlmJointRates{.psi_t_rate_rad_s = s.psi_t_rate_rad_s,
                               .psi_m_rate_rad_s = s.joint_rates.psi_m_rad_s,
                               .theta_m_rate_rad_s = s.joint_rates.theta_m_rad_s});

  can::TlmStatus st;
  st.mode = s.mode;
  st.health = s.flags;  // HealthFlags is can::StatusFlags
  st.aligned = s.aligned;
  st.hold_active = s.hold_active;
  st.param_store_fault = s.param_store_fault;
  st.earth_fixed = s.earth_fixed;
  st.last_cmd_result = s.last_cmd_result;
  st.cmd_reject_count = low_byte(s.commands_rejected);
  st.uptime_s = static_cast<std::uint32_t>((s.uptime_ns / kNsPerS) & 0xFFFFFU);
  send(bus, st);

  const HealthCounters& hc = *s.health;
  send(bus, can::TlmFaults{.dtg_faults = low_byte(hc.dtg_fault_events),
                           .encoder_faults = low_byte(hc.encoder_fault_events),
                           .ins_rejects = low_byte(s.ins_rejects),
                           .can_rx_rejects = low_byte(s.can_rx_rejects),
                           .overruns = low_byte(s.overruns),
                           .bus_off_events = low_byte(hc.bus_off_events)});

  const TimingStats& inner_exec = *s.inner_exec;
  const TimingStats& est_exec = *s.estimator_exec;
  const TimingStats& late = *s.lateness;
  send(bus, can::TlmTiming{.inner_exec_max_s = static_cast<double>(inner_exec.max_ns) * kSPerNs,
                           .inner_late_max_s = static_cast<double>(late.max_ns) * kSPerNs,
                           .est_exec_max_s = static_cast<double>(est_exec.max_ns) * kSPerNs});
  send(bus, can::TlmTimingMean{.inner_exec_mean_s = inner_exec.mean_ns() * kSPerNs,
                               .inner_late_mean_s = late.mean_ns() * kSPerNs,
                               .est_exec_mean_s = est_exec.mean_ns() * kSPerNs});
}

}  // namespace gimbal::fw
