#include "gimbal/lockstep/firmware_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "gimbal/closed_loop/loop_steps.hpp"
#include "gimbal/closed_loop/truth_figures.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/firmware/recording/recording_can_bus.hpp"
#include "gimbal/platform/sim/sim_tick_waiter.hpp"

namespace gimbal::sim::lockstep {

sim::FaultSchedule to_schedule(const FirmwareFaultPlan& plan) {
  sim::FaultSchedule s;
  for (const double t : plan.dtg_crc_error_s) {
    s.events.push_back({.time_s = t, .kind = sim::FaultKind::kDtgCrc});
  }
  for (const double t : plan.ins_frame_drop_s) {
    s.events.push_back({.time_s = t,
                        .kind = sim::FaultKind::kCanDrop,
                        .can_id = drivers::can::InsAttitude1::kId,
                        .can_id_mask = 0x7FF});
  }
  for (const FirmwareFaultPlan::Silence& q : plan.ins_silences) {
    if (q.to_s > q.from_s) {
      s.events.push_back({.time_s = q.from_s,
                          .kind = sim::FaultKind::kInsSilence,
                          .duration_s = q.to_s - q.from_s});
    }
  }
  return s;
}

fw::FirmwareConfig firmware_config_for(const sim::SimConfig& config, const SimBoard& board) {
  fw::FirmwareConfig f;
  f.rates.inner_hz = static_cast<std::uint32_t>(std::llround(config.scenario.inner_rate_hz));
  f.rates.estimator_hz =
      static_cast<std::uint32_t>(std::llround(config.scenario.estimator_rate_hz));
  f.model = config.plant;
  f.controller = config.controller;
  f.estimator = config.estimator;
  f.fusion.latency_compensation = config.fusion.latency_compensation;
  f.fusion.history_steps = config.fusion.history_steps;
  f.dtg = board.dtg_driver_config();
  f.encoders = board.encoder_driver_config();
  f.bias_correction = config.scenario.bias_estimation;
  fw::apply_derived(f);
  return f;
}

std::expected<FirmwareRunOutput, std::string> run_closed_loop_through_firmware(
    const sim::SimConfig& config, const sim::closed_loop::RunOptions& options,
    const FirmwareFaultPlan& faults, const TickHook& hook, const CanRecording& recording,
    const FaultHook& fault_hook, const FirmwareSetup& setup) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto made = SimBoard::create(config);
  if (!made) {
    return std::unexpected(made.error());
  }
  SimBoard& board = **made;
  const sim::ScenarioConfig& sc = config.scenario;
  const double T = sim::inner_period_s(sc);
  const auto total_steps = static_cast<std::uint64_t>(std::llround(sc.duration_s / T));

  sim::FaultSchedule schedule = config.faults;
  const sim::FaultSchedule planned = to_schedule(faults);
  schedule.events.insert(schedule.events.end(), planned.events.begin(), planned.events.end());
  auto injector = FaultInjector::create(board, schedule);
  if (!injector) {
    return std::unexpected(injector.error());
  }
  sim::SimTickWaiter waiter(board.clock(), &board, &board.cpu());
  std::optional<fw::RecordingCanBus> tap;
  if (recording.queue != nullptr) {
    tap.emplace(board.gimbal_can(), board.clock(), *recording.queue);
  }
  fw::Firmware firmware({.dtg_spi = board.dtg_spi(),
                         .encoder_edges = board.encoder_edges(),
                         .can = tap ? static_cast<hal::CanBus&>(*tap) : board.gimbal_can(),
                         .torque = board.torque(),
                         .clock = board.clock(),
                         .bias_store = setup.bias_store,
                         .wall_clock = setup.wall_clock});
  fw::FirmwareConfig fw_config = firmware_config_for(config, board);
  if (setup.edit) {
    setup.edit(fw_config);
  }
  if (auto ok = firmware.start(fw_config, waiter.min_period_ns()); !ok) {
    const fw::ConfigProblem& p = firmware.problem();
    return std::unexpected(
        fmt::format("firmware start: {} ({}: {})", fw::to_string(ok.error()), p.field, p.message));
  }

  FirmwareRunOutput result;
  sim::closed_loop::RunOutput& out = result.run;
  sim::closed_loop::RunSummary& s = out.summary;
  s.seed = sc.seed;
  s.bias_estimation = sc.bias_estimation;
  if (options.record_series) {
    out.series.reserve(sim::closed_loop::series_capacity(total_steps, sc.output_decimation));
  }
  sim::closed_loop::TruthFigures figures(sc);
  if (options.record_inner_truth) {
    figures.keep_inner_rates(sc);
  }
  const auto progress_every = std::max<std::uint64_t>(1, total_steps / 200);
  // Scenario time of a clock time: k T on the grid (as the loop has always counted), the exact
  // time off it (a tick woken late by a CPU stall).
  const auto T_ns = static_cast<std::uint64_t>(std::llround(T * 1e9));
  auto scenario_s = [&board, T, T_ns](std::uint64_t clock_ns) {
    const std::uint64_t since = clock_ns - board.epoch_ns();
    return since % T_ns == 0 ? static_cast<double>(since / T_ns) * T
                             : static_cast<double>(since) * 1e-9;
  };

  std::uint64_t k = 0;  ///< scenario ticks run (after a stall fewer than the grid's)
  for (;;) {
    auto tick = firmware.scheduler().run_once(waiter, board.clock());
    if (!tick) {
      return std::unexpected(fmt::format("scheduler: {}", fw::to_string(tick.error())));
    }
    if (recording.after_tick) {
      recording.after_tick(board);
    }
    if (!board.started()) {
      if (!board.torque().enabled()) {
        if (++result.boot_ticks > kMaxBootTicks) {
          const char* why = firmware.health().reactions().fatal_reason;
          return std::unexpected(fmt::format(
              "the firmware did not enable the amplifiers within {} ticks (mode {}, {}; fatal: "
              "{})",
              kMaxBootTicks, fw::to_string(firmware.mode()),
              fw::to_string(firmware.modes().last_reason()), why != nullptr ? why : "none"));
        }
        continue;
      }
      board.start_scenario(board.clock().time_ns());
    }
    const std::uint64_t now_ns = board.clock().time_ns();
    const double t = scenario_s(now_ns);
    const std::uint64_t grid_k = (now_ns - board.epoch_ns()) / T_ns;
    if (!board.plant_finite()) {
      return std::unexpected(sim::closed_loop::diverged(t, "the plant state"));
    }
    const est::AttitudeBiasEkf& ekf = firmware.estimator().ekf();
    if (!ekf.C_n_m().allFinite() || !ekf.covariance().allFinite()) {
      return std::unexpected(sim::closed_loop::diverged(t, "the estimator state"));
    }
    if (result.aligned_at_s < 0.0 && firmware.mode() == fw::Mode::kStabilize) {
      result.aligned_at_s = t;
    }

    // Truth figures at t_k.
    const Eigen::Matrix3d c_0_n = board.C_0_n();
    // The bias the EKF estimates: the DTG's, less the temperature model's feed-forward.
    const Eigen::Vector2d b_true = board.dtg_bias_rad_s() - firmware.dtg_feed_forward_rad_s();
    const sim::closed_loop::TruthAt truth{t, c_0_n, board.motion_sample(), board.joints_true(),
                                          b_true};
    figures.observe(truth, ekf);
    const hal::TorqueCommand applied = board.torque().applied();
    const fw::InnerState& in = firmware.inner();
    figures.add_torque(applied.tau_a_N_m, applied.tau_e_N_m, in.saturated_a || in.saturated_e);
    if (options.record_series && k % static_cast<std::uint64_t>(sc.output_decimation) == 0) {
      out.series.push_back(figures.record(truth, ekf, board.state(), applied.tau_a_N_m,
                                          applied.tau_e_N_m, firmware.last_nis()));
    }
    if (hook) {
      hook(t, firmware, board);
    }
    if (fault_hook) {
      fault_hook(t, firmware, board, *injector);
    }
    if (grid_k >= total_steps) {
      break;
    }
    ++k;

    // Faults due before the next tick: at its deadline (after overruns the scheduler may skip
    // grid ticks).
    const std::uint64_t next_ns = std::max(firmware.scheduler().next_deadline_ns(), now_ns + 1);
    if (auto ok = injector->before_tick(scenario_s(next_ns)); !ok) {
      return std::unexpected(ok.error());
    }
    if (options.progress && k % progress_every == 0) {
      options.progress(static_cast<double>(k) / static_cast<double>(total_steps));
    }
  }

  figures.finish(s, total_steps, T);
  if (options.record_inner_truth) {
    out.inner_truth = figures.inner_rates();
  }
  const fw::FusionCounters& fc = firmware.estimator().counters();
  s.updates_accepted = fc.fused;
  s.updates_rejected = fc.gated;
  result.counters = firmware.counters();
  result.health = firmware.health().counters();
  result.fusion = fc;
  result.scheduler = firmware.scheduler().counters();
  result.can_rx = firmware.receiver().counters();
  result.final_mode = firmware.mode();
  result.ins_samples_sent = board.ins_samples_sent();
  result.faults_applied = injector->applied();
  if (setup.save_bias_at_end) {
    (void)firmware.save_bias();
  }
  result.warm = firmware.warm_start();
  result.temperature_fit = firmware.temperature_model().current_fit();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace gimbal::sim::lockstep
