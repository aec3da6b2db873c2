#include "gimbal/replay/telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/estimator/ekf_config.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

namespace {
using est::units::kDeg;
using est::units::kDegPerHour;
}  // namespace

TelemetryResult decode_telemetry(const LoadedCapture& capture) {
  TelemetryResult out;
  out.input = capture.report;
  can::HostReceiver rx;
  const std::uint64_t t0 = capture.frames.empty() ? 0 : capture.frames.front().time_us;
  double age_sum = 0.0;
  out.ins_age_min_us = std::numeric_limits<double>::infinity();
  out.ins_age_max_us = -std::numeric_limits<double>::infinity();
  for (const LoadedCapture::Frame& f : capture.frames) {
    if (f.id == can::InsAttitude1::kId && f.dlc == can::kFrameDlc) {
      can::Payload p{};
      std::copy_n(f.data.begin(), p.size(), p.begin());
      can::InsAttitude1 a;
      if (can::check_e2e_crc(can::InsAttitude1::kId, p) &&
          can::unpack(p, a) == can::DecodeStatus::kOk) {
        const double age = can::time_tag_age_us(f.time_us, a.time_tag_us);
        ++out.ins_frames;
        age_sum += age;
        out.ins_age_min_us = std::min(out.ins_age_min_us, age);
        out.ins_age_max_us = std::max(out.ins_age_max_us, age);
      }
      continue;
    }
    if (!is_host_rx_id(f.id)) {
      continue;
    }
    const can::RxVerdict v = rx.receive(f.id, false, f.data.data(), f.dlc, f.time_us);
    if (!can::is_accepted(v) || f.id != can::TlmStatus::kId) {
      continue;
    }
    TelemetryRow r;
    r.t_s = static_cast<double>(f.time_us - t0) * 1e-6;
    const can::TlmStatus& st = rx.latest<can::TlmStatus>().value;
    r.mode = st.mode;
    r.aligned = st.aligned;
    const can::StatusFlags& h = st.health;
    const bool flags[] = {h.ins_silent,    h.ins_invalid,   h.dtg_fault,
                          h.encoder_fault, h.overrun,       h.can_bus_off,
                          h.torque_sat_az, h.torque_sat_el, h.est_divergence,
                          h.can_rx_errors, h.cmd_rejected,  h.encoder_unreferenced};
    for (std::size_t i = 0; i < std::size(flags); ++i) {
      r.status_flags |= flags[i] ? (1U << i) : 0U;
    }
    const can::TlmAttitude& a = rx.latest<can::TlmAttitude>().value;
    r.attitude_deg[0] = a.roll_rad / kDeg;
    r.attitude_deg[1] = a.pitch_rad / kDeg;
    r.attitude_deg[2] = a.yaw_rad / kDeg;
    const can::TlmBias& b = rx.latest<can::TlmBias>().value;
    r.bias_deg_h[0] = b.bx_rad_s / kDegPerHour;
    r.bias_deg_h[1] = b.by_rad_s / kDegPerHour;
    r.bias_deg_h[2] = b.bz_rad_s / kDegPerHour;
    const can::TlmBiasStd& s = rx.latest<can::TlmBiasStd>().value;
    r.bias_sigma_deg_h[0] = s.bx_std_rad_s / kDegPerHour;
    r.bias_sigma_deg_h[1] = s.by_std_rad_s / kDegPerHour;
    r.bias_sigma_deg_h[2] = s.bz_std_rad_s / kDegPerHour;
    const can::TlmTiming& tm = rx.latest<can::TlmTiming>().value;
    r.inner_exec_max_us = tm.inner_exec_max_s * 1e6;
    r.inner_late_max_us = tm.inner_late_max_s * 1e6;
    r.est_exec_max_us = tm.est_exec_max_s * 1e6;
    const can::TlmTimingMean& tn = rx.latest<can::TlmTimingMean>().value;
    r.inner_exec_mean_us = tn.inner_exec_mean_s * 1e6;
    r.inner_late_mean_us = tn.inner_late_mean_s * 1e6;
    r.est_exec_mean_us = tn.est_exec_mean_s * 1e6;
    const can::TlmFaults& fa = rx.latest<can::TlmFaults>().value;
    r.dtg_faults = fa.dtg_faults;
    r.encoder_faults = fa.encoder_faults;
    r.ins_rejects = fa.ins_rejects;
    r.can_rx_rejects = fa.can_rx_rejects;
    r.overruns = fa.overruns;
    r.bus_off_events = fa.bus_off_events;
    out.rows.push_back(r);
  }
  if (out.ins_frames > 0) {
    out.ins_age_mean_us = age_sum / static_cast<double>(out.ins_frames);
  } else {
    out.ins_age_min_us = out.ins_age_max_us = 0.0;
  }
  out.input.host_rx = rx.counters();
  return out;
}

std::string telemetry_csv(const std::vector<TelemetryRow>& rows) {
  std::string s =
      "t_s,mode,aligned,status_flags,roll_deg,pitch_deg,yaw_deg,bias_x_deg_h,bias_y_deg_h,"
      "bias_z_deg_h,sigma_x_deg_h,sigma_y_deg_h,sigma_z_deg_h,inner_exec_max_us,"
      "inner_late_max_us,est_exec_max_us,inner_exec_mean_us,inner_late_mean_us,est_exec_mean_us,"
      "dtg_faults,encoder_faults,ins_rejects,can_rx_rejects,overruns,bus_off_events\n";
  for (const TelemetryRow& r : rows) {
    s += fmt::format(
        "{:.6f},{},{},{},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f},"
        "{:.1f},{:.1f},{:.2f},{:.2f},{:.2f},{},{},{},{},{},{}\n",
        r.t_s, r.mode, r.aligned ? 1 : 0, r.status_flags, r.attitude_deg[0], r.attitude_deg[1],
        r.attitude_deg[2], r.bias_deg_h[0], r.bias_deg_h[1], r.bias_deg_h[2], r.bias_sigma_deg_h[0],
        r.bias_sigma_deg_h[1], r.bias_sigma_deg_h[2], r.inner_exec_max_us, r.inner_late_max_us,
        r.est_exec_max_us, r.inner_exec_mean_us, r.inner_late_mean_us, r.est_exec_mean_us,
        r.dtg_faults, r.encoder_faults, r.ins_rejects, r.can_rx_rejects, r.overruns,
        r.bus_off_events);
  }
  return s;
}

std::vector<std::string> check_running(const TelemetryResult& t) {
  std::vector<std::string> failures;
  if (t.rows.empty()) {
    failures.emplace_back("no GMB_TlmStatus frame in the capture");
    return failures;
  }
  const TelemetryRow& last = t.rows.back();
  if (last.mode != static_cast<std::uint32_t>(can::Mode::kStabilize) || !last.aligned) {
    failures.push_back(fmt::format("the last status is mode {} aligned {}, not STABILIZE aligned",
                                   last.mode, last.aligned ? 1 : 0));
  }
  const auto first =
      std::find_if(t.rows.begin(), t.rows.end(), [](const TelemetryRow& r) { return r.aligned; });
  if (first == t.rows.end()) {
    failures.emplace_back("the estimator never reported aligned");
  } else if (last.t_s - first->t_s < 1.0) {
    failures.push_back(fmt::format("aligned for {:.2f} s only", last.t_s - first->t_s));
  }
  return failures;
}

std::vector<std::string> check_converged(const TelemetryResult& t, const ConvergenceCheck& c) {
  std::vector<std::string> failures = check_running(t);
  // The first sigmas reported once aligned: the prior, before the filter learnt anything.
  const auto first =
      std::find_if(t.rows.begin(), t.rows.end(), [](const TelemetryRow& r) { return r.aligned; });
  if (first == t.rows.end()) {
    return failures;
  }
  const TelemetryRow& last = t.rows.back();
  for (int axis = 1; axis <= 2; ++axis) {
    const double s0 = first->bias_sigma_deg_h[axis];
    const double s1 = last.bias_sigma_deg_h[axis];
    if (!(s1 <= c.max_sigma_deg_h) || !(s1 * c.min_reduction <= s0)) {
      failures.push_back(fmt::format(
          "bias sigma {}: {:.2f} deg/h at the end, {:.2f} at alignment (wanted below {:.2f} and "
          "{:g}x smaller)",
          axis == 1 ? "y" : "z", s1, s0, c.max_sigma_deg_h, c.min_reduction));
    }
  }
  return failures;
}

}  // namespace gimbal::replay
