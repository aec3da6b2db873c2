#include "can_companion.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "gimbal/capture/file_recording.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "gimbal/platform/linux/tick_waiter.hpp"
#include "gimbal/platform/sim/sim_ins_node.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::companion {

namespace {

namespace can = drivers::can;
namespace lx = platform::linux_os;

constexpr double kDegH = est::units::kDegPerHour;

/// One telemetry sample per second, for the convergence history.
struct TelemetryPoint {
  double t_s = 0.0;
  std::uint32_t mode = 0;
  double by_deg_h = 0.0;
  double bz_deg_h = 0.0;
  double sy_deg_h = 0.0;
  double sz_deg_h = 0.0;
};

}  // namespace

int run_can_companion(const sim::SimConfig& config, const CompanionOptions& o) {
  lx::SocketCanBus bus(lx::SocketCanConfig{.interface = o.interface});
  if (!bus.open()) {
    std::fprintf(stderr, "gimbal-sim: %s\n", bus.error_message().c_str());
    return 2;
  }
  lx::LinuxMonotonicClock clock;
  capture::FileRecording recording;
  auto io_bus = recording.open(o.record_path, o.interface, bus, clock);
  if (!io_bus) {
    std::fprintf(stderr, "gimbal-sim: %s\n", io_bus.error().c_str());
    return 2;
  }
  hal::CanBus& io = **io_bus;
  const std::uint64_t epoch_ns =
      o.start_at_unix_s > 0.0 ? lx::monotonic_ns_of_unix_s(o.start_at_unix_s) : lx::monotonic_ns();
  const sim::VehicleMotion motion(config.scenario.motion, config.scenario.motion_track,
                                  config.scenario.earth_rate_enabled, config.scenario.latitude_rad);
  sim::InsModel ins(config.sensors.ins, config.scenario.seed);
  recording.comment(
      fmt::format("gimbal: source=gimbal-sim-can seed={} clock=monotonic_us scenario_epoch_us={}",
                  config.scenario.seed, epoch_ns / est::units::kNsPerUs));
  sim::SimInsNode node(io, {.scenario_epoch_ns = epoch_ns});
  can::HostReceiver rx(can::RxConfig{});
  if (!o.quiet) {
    std::printf(
        "gimbal-sim: INS on %s in real time for %.1f s (scenario t = 0 at monotonic %.3f s)\n",
        o.interface.c_str(), o.duration_s, static_cast<double>(epoch_ns) * 1e-9);
  }

  lx::LinuxTickWaiter waiter;
  std::vector<TelemetryPoint> history;
  double next_point_s = 1.0;
  for (;;) {
    const double t_s = ins.next_receive_time_s();
    if (t_s > o.duration_s) {
      break;
    }
    (void)waiter.wait_until(epoch_ns + static_cast<std::uint64_t>(std::llround(t_s * 1e9)));
    if (auto msg = ins.poll(t_s, motion)) {
      (void)node.send(*msg);  // a refusal (queue full, bus-off) is counted by the node
    }
    (void)can::drain(io, rx, 1024);
    if (t_s >= next_point_s) {
      next_point_s += 1.0;
      const auto& st = rx.latest<can::TlmStatus>();
      const auto& b = rx.latest<can::TlmBias>();
      const auto& s = rx.latest<can::TlmBiasStd>();
      if (st.valid && b.valid && s.valid) {
        history.push_back({t_s, st.value.mode, b.value.by_rad_s / kDegH, b.value.bz_rad_s / kDegH,
                           s.value.by_std_rad_s / kDegH, s.value.bz_std_rad_s / kDegH});
      }
    }
  }
  (void)waiter.wait_until(lx::monotonic_ns() + 100'000'000ULL);  // the last telemetry frames
  (void)can::drain(io, rx, 4096);

  if (!recording.close()) {
    std::fprintf(stderr, "gimbal-sim: the capture %s could not be written in full\n",
                 o.record_path.c_str());
    return 2;
  }
  const auto& st = rx.latest<can::TlmStatus>();
  const auto& timing = rx.latest<can::TlmTiming>();
  const auto& mean = rx.latest<can::TlmTimingMean>();
  nlohmann::json j;
  j["interface"] = o.interface;
  j["ins_samples_sent"] = node.counters().samples;
  j["ins_frames_sent"] = node.counters().frames_sent;
  j["ins_send_failures"] = node.counters().send_failures;
  j["telemetry_frames_accepted"] = rx.counters().accepted;
  j["telemetry_frames_rejected"] = rx.counters().rejected();
  j["status_frames"] = st.updates;
  j["mode"] = st.valid ? static_cast<int>(st.value.mode) : -1;
  j["aligned"] = st.valid && st.value.aligned;
  nlohmann::json h = nlohmann::json::array();
  for (const TelemetryPoint& p : history) {
    h.push_back({{"t_s", p.t_s},
                 {"mode", p.mode},
                 {"bias_deg_h", {p.by_deg_h, p.bz_deg_h}},
                 {"bias_sigma_deg_h", {p.sy_deg_h, p.sz_deg_h}}});
  }
  j["bias_history"] = h;
  j["timing"] = {{"frames", timing.updates},
                 {"inner_exec_max_us", timing.value.inner_exec_max_s * 1e6},
                 {"inner_late_max_us", timing.value.inner_late_max_s * 1e6},
                 {"estimator_exec_max_us", timing.value.est_exec_max_s * 1e6},
                 {"inner_exec_mean_us", mean.value.inner_exec_mean_s * 1e6},
                 {"inner_late_mean_us", mean.value.inner_late_mean_s * 1e6},
                 {"estimator_exec_mean_us", mean.value.est_exec_mean_s * 1e6}};

  // The checks: STABILIZE and aligned at the end; the bias sigmas fell below the limit and
  // min_reduction times below the first ones reported; the loop timing was reported.
  std::vector<std::string> failures;
  if (!st.valid || st.value.mode != static_cast<std::uint32_t>(can::Mode::kStabilize) ||
      !st.value.aligned) {
    failures.emplace_back("the gimbal is not aligned in STABILIZE at the end");
  }
  if (history.size() < 2) {
    failures.emplace_back("fewer than two telemetry samples of the biases");
  } else {
    const TelemetryPoint& first = history.front();
    const TelemetryPoint& last = history.back();
    if (!(last.sy_deg_h < o.max_bias_sigma_deg_h && last.sz_deg_h < o.max_bias_sigma_deg_h)) {
      failures.emplace_back("the bias sigmas did not fall below the limit");
    }
    const double f = o.min_reduction;
    if (!(f * last.sy_deg_h < first.sy_deg_h && f * last.sz_deg_h < first.sz_deg_h)) {
      char what[96];
      std::snprintf(what, sizeof what, "the bias sigmas did not fall %g times below the first ones",
                    f);
      failures.emplace_back(what);
    }
  }
  if (!timing.valid || !mean.valid || !(mean.value.inner_exec_mean_s > 0.0)) {
    failures.emplace_back("no loop timing in the telemetry");
  }
  j["checks_passed"] = failures.empty();
  j["check_failures"] = failures;
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << j.dump(2) << "\n";
  }
  if (!o.quiet) {
    std::printf(
        "gimbal-sim: sent %llu INS samples (%llu send failures); telemetry: %u frames, "
        "%u rejected\n",
        static_cast<unsigned long long>(node.counters().samples),
        static_cast<unsigned long long>(node.counters().send_failures), rx.counters().accepted,
        rx.counters().rejected());
    if (!history.empty()) {
      const TelemetryPoint& a = history.front();
      const TelemetryPoint& b = history.back();
      std::printf(
          "gimbal-sim: bias [deg/h] at %.0f s: y %.1f +- %.1f, z %.1f +- %.1f; at %.0f s: "
          "y %.1f +- %.1f, z %.1f +- %.1f\n",
          a.t_s, a.by_deg_h, a.sy_deg_h, a.bz_deg_h, a.sz_deg_h, b.t_s, b.by_deg_h, b.sy_deg_h,
          b.bz_deg_h, b.sz_deg_h);
    }
    std::printf(
        "gimbal-sim: loop timing from telemetry: inner exec mean %.2f max %.2f us, wake "
        "lateness mean %.1f max %.1f us\n",
        mean.value.inner_exec_mean_s * 1e6, timing.value.inner_exec_max_s * 1e6,
        mean.value.inner_late_mean_s * 1e6, timing.value.inner_late_max_s * 1e6);
    for (const std::string& f : failures) {
      std::printf("gimbal-sim: CHECK FAILED: %s\n", f.c_str());
    }
  }
  return o.check && !failures.empty() ? 1 : 0;
}

}  // namespace gimbal::companion
