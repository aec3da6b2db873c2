#include "record_lockstep.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <memory>

#include "gimbal/capture/metadata.hpp"
#include "gimbal/capture/recorder.hpp"
#include "gimbal/closed_loop/report.hpp"
#include "gimbal/closed_loop/verdict.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"

namespace gimbal::companion {

int record_lockstep(const sim::SimConfig& config, const RecordOptions& options) {
  std::ofstream file(options.path, std::ios::binary | std::ios::trunc);
  if (!file) {
    std::cerr << "gimbal-sim: cannot write " << options.path << "\n";
    return 2;
  }
  // The capture's metadata (seed, epoch, true bias) goes to its sidecar: the capture itself
  // stays plain candump format, which python-can, canplayer and log2asc read as it is.
  const std::string meta_path = capture::metadata_path(options.path);
  std::ofstream meta(meta_path, std::ios::binary | std::ios::trunc);
  if (!meta) {
    std::cerr << "gimbal-sim: cannot write " << meta_path << "\n";
    return 2;
  }
  auto queue = std::make_unique<fw::RecordQueue>();
  capture::CaptureRecorder recorder(file, options.iface, *queue, &meta);
  recorder.comment(fmt::format(
      "gimbal: source=gimbal-sim-lockstep seed={} duration_s={} inner_hz={} estimator_hz={} "
      "bias_estimation={} motion={} clock=sim_us",
      config.scenario.seed, config.scenario.duration_s, config.scenario.inner_rate_hz,
      config.scenario.estimator_rate_hz, config.scenario.bias_estimation ? 1 : 0,
      config.scenario.motion_preset));
  bool epoch_written = false;
  sim::lockstep::CanRecording rec;
  rec.queue = queue.get();
  rec.after_tick = [&](const sim::lockstep::SimBoard& board) {
    if (!epoch_written && board.started()) {
      recorder.comment(
          fmt::format("gimbal: scenario_epoch_us={}", board.epoch_ns() / est::units::kNsPerUs));
      const Eigen::Vector2d b = board.dtg_bias_rad_s() / est::units::kDegPerHour;
      recorder.comment(fmt::format("gimbal: true_dtg_bias_deg_h={:.6f},{:.6f}", b.x(), b.y()));
      epoch_written = true;
    }
    (void)recorder.drain();
  };
  sim::closed_loop::RunOptions run_options;
  run_options.record_series = !options.out_dir.empty();
  drivers::can::HostTransmitter host_tx;
  bool tune_sent = false;
  bool tune_send_failed = false;
  sim::lockstep::TickHook hook;
  if (options.tune) {
    hook = [&](double t, const fw::Firmware& /*firmware*/, sim::lockstep::SimBoard& board) {
      if (!tune_sent && t >= options.tune->at_s) {
        tune_sent = true;
        tune_send_failed = !board.host_can().send(
            drivers::can::to_hal(host_tx.encode_next(options.tune->command)));
      }
    };
  }
  auto run = sim::lockstep::run_closed_loop_through_firmware(config, run_options, {}, hook, rec);
  recorder.stop();
  if (!run) {
    std::cerr << "gimbal-sim: through the firmware: " << run.error() << "\n";
    return 1;
  }
  if (options.tune && (!tune_sent || tune_send_failed)) {
    std::cerr << "gimbal-sim: the GMB_CmdTune of --tune-at " << options.tune->at_s
              << (tune_sent ? " s could not be sent\n" : " s is after the run's end\n");
    return 1;
  }
  if (options.tune && run->counters.tune_runs == 0) {
    std::cerr << "gimbal-sim: the firmware did not start the tuning run of --tune-at (it "
                 "starts from STABILIZE or CAGE, within [firmware.tune]; docs/tuning.md)\n";
    return 1;
  }
  const capture::RecorderStats st = recorder.stats();
  if (!file || !meta || st.refused > 0 || st.overflows > 0) {
    std::cerr << "gimbal-sim: " << recorder.summary() << "\n";
    return 2;
  }
  const sim::closed_loop::RunSummary& s = run->run.summary;
  const sim::closed_loop::RunVerdict verdict = sim::closed_loop::judge(s, config.verdict);
  for (const std::string& r : verdict.reasons) {
    std::cerr << "gimbal-sim: through the firmware: " << r << "\n";
  }
  if (!options.quiet) {
    std::cout << fmt::format(
        "gimbal-sim: {:.0f} s through the firmware in lock-step, seed {}: drift {:.4f} deg, "
        "bias RMS {:.2f} / {:.2f} deg/h\n  {}\n  written to {}\n",
        config.scenario.duration_s, config.scenario.seed, s.los_drift_total_deg,
        s.bias_error_rms_y_deg_h, s.bias_error_rms_z_deg_h, recorder.summary(), options.path);
  }
  if (!options.out_dir.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    std::ofstream sj(fs::path(options.out_dir) / "summary.json");
    std::ofstream csv(fs::path(options.out_dir) / "series_filter_on.csv");
    nlohmann::json j = sim::closed_loop::mode_json({s});
    j["verdict"] = sim::closed_loop::verdicts_json({verdict}, config.verdict);
    j["verdict"]["reasons"] = verdict.reasons;
    sj << j.dump(2) << "\n";
    csv << sim::closed_loop::series_csv(run->run.series);
    if (!sj || !csv) {
      std::cerr << "gimbal-sim: cannot write into " << options.out_dir << "\n";
      return 2;
    }
  }
  return verdict.failed ? 1 : 0;
}

}  // namespace gimbal::companion
