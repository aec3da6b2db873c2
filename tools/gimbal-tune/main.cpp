// gimbal-tune: a new gimbal's bring-up (docs/tuning.md).
//
//   gimbal-tune identify CAPTURE [--config FILE] [--out DIR] [--no-plots] [--segment N]
//                        [--min-coherence C] [--f-min HZ] [--f-max HZ]
//
// Exit status: 0 done; 2 a bad command line, config or capture (no tuning run, too little
// coherence, a saturated excitation, too many lost samples); 1 the outputs could not be written.
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/number_checks.hpp"
#include "gimbal/platform/linux/run_program.hpp"
#include "identify.hpp"
#include "identify_json.hpp"
#include "tune_capture.hpp"

namespace {

namespace fs = std::filesystem;
namespace lx = gimbal::platform::linux_os;
namespace tc = gimbal::tunecli;

constexpr int kExitBad = lx::kExitBadCommandLine;

struct IdentifyArgs {
  std::string capture;
  std::string config;
  std::string out_dir = "out/gimbal-tune";
  bool no_plots = false;
  std::size_t segment = 4096;
  double min_coherence = 0.8;
  double f_min_hz = 1.0;
  double f_max_hz = 0.0;
};

std::string describe(const tc::AxisIdentification& id) {
  std::string res;
  for (const auto& r : id.fit.resonances) {
    res += fmt::format(" {:.2f} Hz (zeta {:.3f})", r.frequency_hz, r.damping);
  }
  const auto& m = id.margins;
  return fmt::format(
      "{} run, {:.1f} s ({} samples, {} lost, {} segments):\n"
      "  fit: J {:.5g} kg m^2, b {:.4g} N m s/rad, delay {:.3g} ms beyond the hold, "
      "resonances:{} (RMS log error {:.3f} over {} bins)\n"
      "  measured loop: gain margin {} at {}, phase margin {} at {}, bandwidth {:.1f} Hz\n",
      gimbal::tunecli::to_string(id.axis), id.duration_s, id.samples, id.lost,
      id.response.plant.segments, id.fit.inertia_kg_m2, id.fit.friction_N_m_s_rad,
      id.fit.delay_s * 1e3, res.empty() ? " none" : res, id.fit.rms_log_error, id.fit.bins_used,
      m.gain_margin_found ? fmt::format("{:.1f} dB", m.gain_margin_db) : std::string("none"),
      m.gain_margin_found ? fmt::format("{:.1f} Hz", m.phase_crossover_hz) : std::string("-"),
      m.phase_margin_found ? fmt::format("{:.1f} deg", m.phase_margin_deg) : std::string("none"),
      m.phase_margin_found ? fmt::format("{:.1f} Hz", m.gain_crossover_hz) : std::string("-"),
      m.closed_loop_bandwidth_hz);
}

int run_identify(const IdentifyArgs& a) {
  gimbal::hostcfg::HostConfig config = gimbal::hostcfg::default_host_config();
  if (!a.config.empty()) {
    auto c = gimbal::hostcfg::load_host_config_file(a.config);
    if (!c) {
      std::cerr << "gimbal-tune: " << c.error() << "\n";
      return kExitBad;
    }
    config = std::move(*c);
  }
  auto capture = tc::read_tune_capture_file(a.capture);
  if (!capture) {
    std::cerr << "gimbal-tune: " << capture.error() << "\n";
    return kExitBad;
  }
  std::vector<tc::AxisIdentification> results;
  for (const tc::TuneSeries& run : capture->runs) {
    const auto& ctl = config.gimbal.controller;
    const tc::IdentifyOptions o{.sample_rate_hz = config.gimbal.inner_rate_hz,
                                .segment = a.segment,
                                .min_coherence = a.min_coherence,
                                .f_min_hz = a.f_min_hz,
                                .f_max_hz = a.f_max_hz,
                                .torque_limit_N_m = run.axis == tc::TuneAxisName::kAzimuth
                                                        ? ctl.tau_max_a_N_m
                                                        : ctl.tau_max_e_N_m};
    auto id = tc::identify_run(run, o);
    if (!id) {
      std::cerr << "gimbal-tune: " << a.capture << ": " << id.error() << "\n";
      return kExitBad;
    }
    std::cout << describe(*id);
    results.push_back(std::move(*id));
  }
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  const fs::path json_path = fs::path(a.out_dir) / "identify.json";
  std::ofstream json(json_path);
  json << tc::identify_document(a.capture, results).dump(1) << "\n";
  if (ec || !json) {
    std::cerr << "gimbal-tune: cannot write " << json_path.string() << "\n";
    return 1;
  }
  json.close();
  std::cout << "  written: " << json_path.string() << "\n";
  if (!a.no_plots) {
    const std::vector<std::string> plot{"/usr/bin/python3", GIMBAL_TUNE_PLOT_SCRIPT, "identify",
                                        json_path.string(), a.out_dir};
    const auto rc = lx::run_program(plot);
    if (!rc || *rc != 0) {
      std::cerr << "gimbal-tune: plotting failed ("
                << (rc ? fmt::format("the plot script exited {}", *rc) : rc.error().message)
                << "; it needs Debian's python3-matplotlib); identify.json is written\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gimbal-tune: identify a gimbal from a tuning run, design its loop, report its "
      "stabilization accuracy (docs/tuning.md)"};
  app.require_subcommand(1);
  IdentifyArgs id;
  CLI::App* identify =
      app.add_subcommand("identify", "plant, loop and margins from a capture's tuning runs");
  identify->add_option("CAPTURE", id.capture, "candump log with GMB_TuneSample frames")
      ->required()
      ->check(CLI::ExistingFile);
  identify->add_option("--config", id.config, "the gimbal's TOML config (the rate, the limits)")
      ->check(CLI::ExistingFile);
  identify->add_option("--out", id.out_dir, "output folder (identify.json, PNG plots)");
  identify->add_flag("--no-plots", id.no_plots, "do not run the plot script");
  identify->add_option("--segment", id.segment, "Welch segment in samples (a power of two)")
      ->check(lx::decimal_in(16, 1U << 22));
  identify->add_option("--min-coherence", id.min_coherence, "bins below it are not used")
      ->check(lx::finite_in(0.05, 0.999));
  identify->add_option("--f-min", id.f_min_hz, "the fit's lowest frequency, Hz")
      ->check(lx::finite_in(0.01, 1e5));
  identify->add_option("--f-max", id.f_max_hz, "the fit's highest frequency, Hz (0: 0.45 fs)")
      ->check(lx::finite_in(0.0, 1e5));
  if (auto status = lx::parse_command_line(app, argc, argv)) {
    return *status;
  }
  if (identify->parsed()) {
    return run_identify(id);
  }
  return kExitBad;
}
