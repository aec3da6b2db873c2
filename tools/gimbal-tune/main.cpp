// gimbal-tune: a new gimbal's bring-up (docs/tuning.md).
//
//   gimbal-tune identify CAPTURE [--config FILE] [--out DIR] [--no-plots] [--segment N]
//                        [--min-coherence C] [--f-min HZ] [--f-max HZ] [--max-lost-percent P]
//                        [--check-inertia-percent P]
//   gimbal-tune design   CAPTURE [the same] [--wn-hz HZ] [--xi XI] [--min-gain-margin-db DB]
//                        [--min-phase-margin-deg DEG] [--wn-floor-hz HZ]
//                        [--notch-pole-damping Z] [--overlay FILE]
//   gimbal-tune report   CAPTURE [--config FILE]... [--out DIR] [--truth] [--from-s S]
//   gimbal-tune command  [--axis A] [--kind K] [--amplitude N_M] [--f-start HZ] [--f-end HZ]
//                        [--duration S] [--stop] [--counter N]
//
// identify --check-inertia-percent P: exit 1 when a run's fitted inertia is more than P % off
// the config's [plant] (a check that the model the loop uses is the gimbal's). command prints
// one GMB_CmdTune as cansend takes it (ID#DATA in hex), e.g. cansend vcan0 $(gimbal-tune command).
//
// Exit status: 0 done (report: the specification met, or none given); 1 an output could not be
// written, or report's specification failed; 2 a bad command line, config or capture (no tuning
// run, too little coherence, a saturated excitation, too many lost samples); 1 the outputs could
// not be written.
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "design_command.hpp"
#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/number_checks.hpp"
#include "gimbal/platform/linux/run_program.hpp"
#include "gimbal/platform/linux/tune_command_options.hpp"
#include "identify.hpp"
#include "identify_json.hpp"
#include "report_command.hpp"
#include "tune_capture.hpp"

namespace {

namespace fs = std::filesystem;
namespace lx = gimbal::platform::linux_os;
namespace tc = gimbal::tunecli;

constexpr int kExitBad = lx::kExitBadCommandLine;

struct IdentifyArgs {
  std::string capture;
  std::vector<std::string> configs;  ///< --config, in order
  std::string out_dir = "out/gimbal-tune";
  bool no_plots = false;
  std::size_t segment = 4096;
  double min_coherence = 0.8;
  double f_min_hz = 1.0;
  double f_max_hz = 0.0;
  double check_inertia_percent = 0.0;  ///< 0: no check
  double max_lost_percent = 1.0;
};

/// The fit's inertia against the config's model, in percent of the model's.
double inertia_error_percent(const tc::AxisIdentification& id) {
  return (id.fit.inertia_kg_m2 / id.model_inertia_kg_m2 - 1.0) * 100.0;
}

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
             "  measured loop: gain margin {} at {}, phase margin {} at {}, bandwidth {:.1f} Hz, "
             "natural frequency {:.1f} Hz\n",
             gimbal::tunecli::to_string(id.axis), id.duration_s, id.samples, id.lost,
             id.response.plant.segments, id.fit.inertia_kg_m2, id.fit.friction_N_m_s_rad,
             id.fit.delay_s * 1e3, res.empty() ? " none" : res, id.fit.rms_log_error,
             id.fit.bins_used,
             m.gain_margin_found ? fmt::format("{:.1f} dB", m.gain_margin_db) : std::string("none"),
             m.gain_margin_found ? fmt::format("{:.1f} Hz", m.phase_crossover_hz)
                                 : std::string("-"),
             m.phase_margin_found ? fmt::format("{:.1f} deg", m.phase_margin_deg)
                                  : std::string("none"),
             m.phase_margin_found ? fmt::format("{:.1f} Hz", m.gain_crossover_hz)
                                  : std::string("-"),
             m.closed_loop_bandwidth_hz, id.natural_frequency_hz) +
         fmt::format(
             "  model: J {:.5g} kg m^2 in the config's [plant]; the fit is {:+.1f} % off it\n",
             id.model_inertia_kg_m2, inertia_error_percent(id));
}

/// The config and the identification of every run of the capture; or the exit status.
struct Identified {
  gimbal::hostcfg::HostConfig config;
  std::vector<tc::AxisIdentification> runs;
};

std::variant<Identified, int> identify_capture(const IdentifyArgs& a) {
  Identified out{.config = gimbal::hostcfg::default_host_config(), .runs = {}};
  auto c = gimbal::hostcfg::load_host_config_files(a.configs);
  if (!c) {
    std::cerr << "gimbal-tune: " << c.error() << "\n";
    return kExitBad;
  }
  out.config = std::move(*c);
  auto capture = tc::read_tune_capture_file(
      a.capture, {.sample_period_s = 1.0 / out.config.gimbal.inner_rate_hz});
  if (!capture) {
    std::cerr << "gimbal-tune: " << capture.error() << "\n";
    return kExitBad;
  }
  for (const tc::TuneSeries& run : capture->runs) {
    const auto& ctl = out.config.gimbal.controller;
    const tc::IdentifyOptions o{.sample_rate_hz = out.config.gimbal.inner_rate_hz,
                                .segment = a.segment,
                                .min_coherence = a.min_coherence,
                                .f_min_hz = a.f_min_hz,
                                .f_max_hz = a.f_max_hz,
                                .torque_limit_N_m = run.axis == tc::TuneAxisName::kAzimuth
                                                        ? ctl.tau_max_a_N_m
                                                        : ctl.tau_max_e_N_m,
                                .max_lost_fraction = a.max_lost_percent / 100.0};
    auto id = tc::identify_run(run, o);
    if (!id) {
      std::cerr << "gimbal-tune: " << a.capture << ": " << id.error() << "\n";
      return kExitBad;
    }
    const Eigen::Matrix2d m0 =
        gimbal::ctl::linearize_at_paper_point(out.config.gimbal.plant).M0_kg_m2;
    const int index = run.axis == tc::TuneAxisName::kAzimuth ? 0 : 1;
    id->model_inertia_kg_m2 = m0(index, index);
    std::cout << describe(*id);
    out.runs.push_back(std::move(*id));
  }
  return out;
}

/// Writes text to path (creating its folder); false with a message when it cannot.
bool write_file(const fs::path& path, const std::string& text) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
  }
  std::ofstream f(path);
  f << text;
  f.close();
  if (ec || !f) {
    std::cerr << "gimbal-tune: cannot write " << path.string() << "\n";
    return false;
  }
  std::cout << "  written: " << path.string() << "\n";
  return true;
}

int run_identify(const IdentifyArgs& a) {
  auto id = identify_capture(a);
  if (const int* status = std::get_if<int>(&id)) {
    return *status;
  }
  const std::vector<tc::AxisIdentification>& results = std::get<Identified>(id).runs;
  const fs::path json_path = fs::path(a.out_dir) / "identify.json";
  if (!write_file(json_path, tc::identify_document(a.capture, results).dump(1) + "\n")) {
    return 1;
  }
  bool inertia_ok = true;
  if (a.check_inertia_percent > 0.0) {
    for (const tc::AxisIdentification& r : results) {
      const double e = inertia_error_percent(r);
      const bool ok = std::abs(e) <= a.check_inertia_percent;
      std::cout << fmt::format("check: {} inertia {:+.1f} % off the model (limit {} %): {}\n",
                               tc::to_string(r.axis), e, a.check_inertia_percent,
                               ok ? "PASS" : "FAIL");
      inertia_ok = inertia_ok && ok;
    }
  }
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
  return inertia_ok ? 0 : 1;
}

struct CommandArgs {
  lx::TuneCommandOptions tune;
  bool stop = false;
  std::uint64_t counter = 0;
};

/// One GMB_CmdTune as cansend's ID#DATA.
int run_command(const CommandArgs& a) {
  gimbal::drivers::can::CmdTune c = a.tune.resolved();
  c.start = !a.stop;
  std::uint8_t saturated = 0;
  const gimbal::drivers::can::RawFrame f =
      gimbal::drivers::can::encode(c, static_cast<std::uint8_t>(a.counter), &saturated);
  if (saturated != 0) {  // the options' ranges are the frame's: not reached
    std::cerr << "gimbal-tune: command: a value does not fit GMB_CmdTune\n";
    return kExitBad;
  }
  std::string data;
  for (std::size_t i = 0; i < f.dlc; ++i) {
    data += fmt::format("{:02X}", f.data[i]);
  }
  std::cout << fmt::format("{:03X}#{}\n", f.id, data);
  return 0;
}

struct DesignArgs {
  gimbal::tune::DesignOptions options;
  std::string overlay;  ///< "": <out>/overlay.toml
};

int run_design(const IdentifyArgs& a, const DesignArgs& d) {
  auto id = identify_capture(a);
  if (const int* status = std::get_if<int>(&id)) {
    return *status;
  }
  const Identified& ident = std::get<Identified>(id);
  // The last run of each axis: a user repeats a run to improve it.
  std::optional<gimbal::tune::PlantFit> az;
  std::optional<gimbal::tune::PlantFit> el;
  for (const tc::AxisIdentification& r : ident.runs) {
    (r.axis == tc::TuneAxisName::kAzimuth ? az : el) = r.fit;
  }
  const gimbal::tune::DesignOptions asked = tc::with_allowances(d.options);
  std::cout << fmt::format(
      "design: margins of at least {} dB and {} deg, designed for {} dB and {} deg on the fit "
      "(the allowance for the identification's uncertainty)\n",
      d.options.min_gain_margin_db, d.options.min_phase_margin_deg, asked.min_gain_margin_db,
      asked.min_phase_margin_deg);
  auto design = gimbal::tune::design_loop(az, el, asked);
  if (!design) {
    std::cerr << "gimbal-tune: design: " << design.error() << "\n";
    return kExitBad;
  }
  std::cout << tc::describe(*design);
  auto overlay = gimbal::tune::overlay_toml(*design, ident.config.gimbal);
  if (!overlay) {
    std::cerr << "gimbal-tune: design: the overlay is refused: " << overlay.error() << "\n";
    return kExitBad;
  }
  const fs::path overlay_path =
      d.overlay.empty() ? fs::path(a.out_dir) / "overlay.toml" : fs::path(d.overlay);
  const bool ok =
      write_file(fs::path(a.out_dir) / "design.json", tc::to_json(*design).dump(1) + "\n") &&
      write_file(overlay_path, *overlay);
  return ok ? 0 : 1;
}

struct ReportArgs {
  std::string capture;
  bool truth = false;   ///< capture is a gimbal-sim --truth-rates file
  double from_s = 0.0;  ///< the report starts this long after the record's start
  std::vector<std::string> configs;
  std::string out_dir = "out/gimbal-tune";
};

int run_report(const ReportArgs& a) {
  auto config = gimbal::hostcfg::load_host_config_files(a.configs);
  if (!config) {
    std::cerr << "gimbal-tune: " << config.error() << "\n";
    return kExitBad;
  }
  auto spec = tc::read_accuracy_spec(a.configs);
  if (!spec) {
    std::cerr << "gimbal-tune: " << spec.error() << "\n";
    return kExitBad;
  }
  std::ifstream in(a.capture, std::ios::binary);
  auto series = a.truth ? tc::read_truth_rates(in, config->gimbal.inner_rate_hz)
                        : tc::read_report_series(in, config->gimbal.estimator_rate_hz);
  if (!series) {
    std::cerr << "gimbal-tune: " << a.capture << ": " << series.error() << "\n";
    return kExitBad;
  }
  if (auto dropped = tc::drop_start(*series, a.from_s); !dropped) {
    std::cerr << "gimbal-tune: " << a.capture << ": " << dropped.error() << "\n";
    return kExitBad;
  }
  auto report = tc::report_accuracy(*series, *spec);
  if (!report) {
    std::cerr << "gimbal-tune: " << a.capture << ": " << report.error() << "\n";
    return kExitBad;
  }
  std::cout << tc::describe(*report);
  if (!series->have_base) {
    std::cout << "  (no INS rates in the capture: no base-motion rejection)\n";
  }
  if (!*spec) {
    std::cout << "  no [accuracy] specification in the config: figures only\n";
  }
  nlohmann::json j = {{"capture", a.capture},
                      {"source", a.truth ? "truth" : "gyro"},
                      {"lost_steps", series->lost_steps},
                      {"axes", tc::to_json(*report)}};
  if (!write_file(fs::path(a.out_dir) / "report.json", j.dump(1) + "\n")) {
    return 1;
  }
  bool pass = true;
  for (const tc::AxisAccuracy& axis : *report) {
    pass = pass && (!axis.evaluation || axis.evaluation->pass);
  }
  return pass ? 0 : 1;
}

/// identify's options, which design takes too.
void add_identify_options(CLI::App* c, IdentifyArgs& id) {
  c->add_option("CAPTURE", id.capture, "candump log with GMB_TuneSample frames")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--config", id.configs,
                "the gimbal's TOML config (the rate, the limits, the base); repeat it to overlay")
      ->check(CLI::ExistingFile)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  c->add_option("--out", id.out_dir, "output folder");
  c->add_option("--segment", id.segment, "Welch segment in samples (a power of two)")
      ->check(lx::decimal_in(16, 1U << 22));
  c->add_option("--min-coherence", id.min_coherence, "bins below it are not used")
      ->check(lx::finite_in(0.05, 0.999));
  c->add_option("--f-min", id.f_min_hz, "the fit's lowest frequency, Hz")
      ->check(lx::finite_in(0.01, 1e5));
  c->add_option("--f-max", id.f_max_hz, "the fit's highest frequency, Hz (0: 0.45 fs)")
      ->check(lx::finite_in(0.0, 1e5));
  c->add_option("--max-lost-percent", id.max_lost_percent,
                "refuse a run with more of its samples missing, filled by interpolation "
                "(default 1)")
      ->check(lx::finite_in(0.0, 50.0));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gimbal-tune: identify a gimbal from a tuning run, design its loop, report its "
      "stabilization accuracy (docs/tuning.md)"};
  app.require_subcommand(1);
  IdentifyArgs id;
  CLI::App* identify = app.add_subcommand(
      "identify", "plant, loop and margins from a capture's tuning runs (identify.json, PNG)");
  add_identify_options(identify, id);
  identify->add_flag("--no-plots", id.no_plots, "do not run the plot script");
  identify
      ->add_option("--check-inertia-percent", id.check_inertia_percent,
                   "exit 1 when a fitted inertia is more than this off the config's [plant], %")
      ->check(lx::finite_positive(1e3));
  IdentifyArgs design_id;
  DesignArgs design_args;
  gimbal::tune::DesignOptions& dopt = design_args.options;
  CLI::App* design = app.add_subcommand(
      "design", "PI gains, inertia and notches from a capture's tuning runs (a config overlay)");
  add_identify_options(design, design_id);
  design->add_option("--wn-hz", dopt.wn_hz, "target natural frequency, Hz (default 100)")
      ->check(lx::finite_positive(1e4));
  design->add_option("--xi", dopt.xi, "target damping (default 0.8)")
      ->check(lx::finite_positive(100.0));
  design->add_option("--min-gain-margin-db", dopt.min_gain_margin_db, "default 6")
      ->check(lx::finite_in(0.0, 60.0));
  design->add_option("--min-phase-margin-deg", dopt.min_phase_margin_deg, "default 45")
      ->check(lx::finite_in(0.0, 179.0));
  design
      ->add_option("--wn-floor-hz", dopt.wn_floor_hz,
                   "the lowest target tried before the design is refused (default 5)")
      ->check(lx::finite_positive(1e4));
  design
      ->add_option("--notch-pole-damping", dopt.notch_pole_damping,
                   "a notch's pole damping, its width (default 0.2; wider lets the loop go "
                   "faster past a resonance)")
      ->check(lx::finite_in(0.01, 0.99));
  design->add_option("--overlay", design_args.overlay,
                     "where the overlay goes (default <out>/overlay.toml)");
  ReportArgs report_args;
  CLI::App* report = app.add_subcommand(
      "report", "the sight line's jitter per band and base-motion rejection, against [accuracy]");
  report->add_option("CAPTURE", report_args.capture, "candump log with GMB_EstDtg and INS frames")
      ->required()
      ->check(CLI::ExistingFile);
  report
      ->add_option("--config", report_args.configs,
                   "the gimbal's TOML config with its [accuracy] specification; repeat it")
      ->check(CLI::ExistingFile)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  report->add_option("--out", report_args.out_dir, "output folder (report.json)");
  report->add_flag("--truth", report_args.truth,
                   "CAPTURE is a simulation's truth at the inner rate (gimbal-sim --truth-rates: "
                   "truth_rates_<mode>.csv), not a candump log");
  report
      ->add_option("--from-s", report_args.from_s,
                   "leave out the record's first S seconds (a start-up transient)")
      ->check(lx::finite_in(0.0, 1e6));
  CommandArgs command_args;
  CLI::App* command = app.add_subcommand(
      "command", "print a GMB_CmdTune as cansend takes it (cansend IFACE $(gimbal-tune command))");
  lx::add_tune_command_options(*command, command_args.tune, "--", nullptr);
  command->add_flag("--stop", command_args.stop, "a command that stops a running run");
  command
      ->add_option("--counter", command_args.counter,
                   "the frame's E2E counter, 0..14 (the firmware takes any for a first frame)")
      ->check(lx::decimal_in(0, gimbal::drivers::can::kCounterModulo - 1));
  if (auto status = lx::parse_command_line(app, argc, argv)) {
    return *status;
  }
  if (identify->parsed()) {
    return run_identify(id);
  }
  if (design->parsed()) {
    return run_design(design_id, design_args);
  }
  if (report->parsed()) {
    return run_report(report_args);
  }
  if (command->parsed()) {
    return run_command(command_args);
  }
  return kExitBad;
}
