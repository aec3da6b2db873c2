// gimbal-sim: the paper's scenario in closed loop (docs/results.md, docs/config.md).
//
// Exit status: 0 done, 1 a run failed (diverged), 2 bad command line or config.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <numeric>
#include <thread>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "can_companion.hpp"
#include "gimbal/closed_loop/monte_carlo.hpp"
#include "gimbal/closed_loop/report.hpp"
#include "gimbal/scenario/config.hpp"
#include "record_lockstep.hpp"

namespace {

namespace fs = std::filesystem;
using gimbal::loop::RunSummary;

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

void print_figures(const char* mode, const std::vector<RunSummary>& runs) {
  const bool many = runs.size() > 1;
  const RunSummary s = many ? gimbal::loop::summarize(runs).median : runs.front();
  const RunSummary p = many ? gimbal::loop::summarize(runs).p95 : runs.front();
  std::cout << fmt::format("\n{} ({} run{}{}):\n", mode, runs.size(), many ? "s" : "",
                           many ? ", median [95th percentile]" : "");
  auto line = [&](const char* name, double a, double b, const char* unit) {
    if (many) {
      std::cout << fmt::format("  {:<34} {:>10.4f} [{:>10.4f}] {}\n", name, a, b, unit);
    } else {
      std::cout << fmt::format("  {:<34} {:>10.4f} {}\n", name, a, unit);
    }
  };
  line("sight-line drift azimuth", s.los_drift_az_deg, p.los_drift_az_deg, "deg");
  line("sight-line drift elevation", s.los_drift_el_deg, p.los_drift_el_deg, "deg");
  line("sight-line drift total", s.los_drift_total_deg, p.los_drift_total_deg, "deg");
  line("sight-line drift max over run", s.los_drift_max_deg, p.los_drift_max_deg, "deg");
  line("bias error RMS y (last 60 s)", s.bias_error_rms_y_deg_h, p.bias_error_rms_y_deg_h, "deg/h");
  line("bias error RMS z (last 60 s)", s.bias_error_rms_z_deg_h, p.bias_error_rms_z_deg_h, "deg/h");
  line("bias within 10 deg/h, y", s.bias_convergence_y_s, p.bias_convergence_y_s, "s");
  line("bias within 10 deg/h, z", s.bias_convergence_z_s, p.bias_convergence_z_s, "s");
  line("sight-line jitter RMS (> 5 Hz)", s.los_jitter_rms_urad, p.los_jitter_rms_urad, "urad");
  line("wall time per run", s.wall_s, p.wall_s, "s");
}

int run(int argc, char** argv) {
  CLI::App app{
      "gimbal-sim: the two-axis gimbal, its gyro-bias estimation filter and its "
      "stabilization loop in closed loop on the paper's scenario"};
  std::string config_path;
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  std::string bias_mode = "both";
  std::size_t runs = 1;
  unsigned threads = std::max(1U, std::thread::hardware_concurrency());
  std::string out_dir = "out/gimbal-sim";
  bool no_plots = false;
  bool print_config = false;
  bool quiet = false;
  gimbal::companion::CompanionOptions can_opts;
  app.add_option("--config", config_path, "TOML config overlaid on the built-in paper scenario")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration_s, "simulated time in seconds (overrides the config)")
      ->check(CLI::PositiveNumber);
  auto* seed_opt = app.add_option("--seed", seed, "first random seed (overrides the config)");
  app.add_option("--bias-estimation", bias_mode,
                 "on: filter fed back; off: not fed back (paper Fig. 4); both: one run of each")
      ->check(CLI::IsMember({"on", "off", "both"}));
  app.add_option("--runs", runs, "Monte Carlo runs per mode, seeds seed, seed+1, ...")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  app.add_option("--threads", threads, "worker threads for --runs")->check(CLI::Range(1U, 256U));
  app.add_option("--out", out_dir, "output folder (summary.json, CSV series, plots)");
  app.add_flag("--no-plots", no_plots, "do not run the plot script");
  app.add_flag("--print-config", print_config, "print the effective config as TOML and exit");
  app.add_flag("--quiet", quiet, "no progress line");
  app.add_option("--can", can_opts.interface,
                 "real-time companion of gimbal-fw: send the scenario's INS on this CAN "
                 "interface and read the telemetry back");
  app.add_option("--start-at", can_opts.start_at_unix_s,
                 "with --can: scenario t = 0 as a Unix time (give gimbal-fw the same)");
  app.add_flag("--check", can_opts.check,
               "with --can: fail unless the telemetry shows the biases converged and the timing");
  app.add_option("--check-max-sigma", can_opts.max_bias_sigma_deg_h,
                 "with --check: both bias sigmas must end below this, deg/h")
      ->check(CLI::PositiveNumber);
  app.add_option("--check-min-reduction", can_opts.min_reduction,
                 "with --check: ... and this many times below the first ones reported")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--telemetry-json", can_opts.json_path, "with --can: write what was received");
  std::string record_path;
  std::string record_iface = "can0";
  app.add_option("--record", record_path,
                 "write a CAN capture (candump -l format): with --can, what is sent and "
                 "received; without, run the scenario through the firmware in lock-step and "
                 "write every frame on its bus (bias estimation as --bias-estimation on|off)");
  app.add_option("--record-iface", record_iface,
                 "interface name written in a lock-step capture's lines");
  CLI11_PARSE(app, argc, argv);

  auto loaded =
      config_path.empty()
          ? std::expected<gimbal::sim::SimConfig, std::string>(gimbal::sim::default_config())
          : gimbal::sim::load_config_file(config_path);
  if (!loaded) {
    std::cerr << "gimbal-sim: config refused:\n" << loaded.error() << "\n";
    return 2;
  }
  gimbal::sim::SimConfig config = *loaded;
  if (duration_s > 0.0) {
    config.scenario.duration_s = duration_s;
  }
  if (*seed_opt) {
    config.scenario.seed = seed;
  }
  if (auto ok = gimbal::sim::validate_config(config); !ok) {
    std::cerr << "gimbal-sim: config refused:\n" << ok.error() << "\n";
    return 2;
  }
  if (print_config) {
    std::cout << gimbal::sim::to_toml(config);
    return 0;
  }
  if (!can_opts.interface.empty()) {
    can_opts.duration_s = config.scenario.duration_s;
    can_opts.quiet = quiet;
    can_opts.record_path = record_path;
    return gimbal::companion::run_can_companion(config, can_opts);
  }
  if (!record_path.empty()) {
    if (bias_mode == "both") {
      bias_mode = "on";
    }
    config.scenario.bias_estimation = bias_mode == "on";
    return gimbal::companion::record_lockstep(
        config, {.path = record_path, .iface = record_iface, .out_dir = out_dir, .quiet = quiet});
  }

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "gimbal-sim: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  const bool tty = !quiet && isatty(fileno(stderr)) != 0;
  std::vector<std::uint64_t> seeds(runs);
  std::iota(seeds.begin(), seeds.end(), config.scenario.seed);

  nlohmann::json summary;
  summary["scenario"] = config_path.empty() ? "built-in paper scenario" : config_path;
  summary["duration_s"] = config.scenario.duration_s;
  summary["runs"] = runs;
  summary["first_seed"] = config.scenario.seed;
  summary["closed_loop_bandwidth_hz"] =
      gimbal::loop::closed_loop_bandwidth_hz(config.controller.wn_hz, config.controller.xi);
  summary["design"] = {{"wn_hz", config.controller.wn_hz}, {"xi", config.controller.xi}};

  std::vector<std::pair<std::string, bool>> modes;
  if (bias_mode != "on") {
    modes.emplace_back("filter_off", false);
  }
  if (bias_mode != "off") {
    modes.emplace_back("filter_on", true);
  }
  for (const auto& [name, on] : modes) {
    gimbal::sim::SimConfig c = config;
    c.scenario.bias_estimation = on;
    const std::string label = on ? "bias estimation on" : "bias estimation off";
    // The first seed's run records the series for the CSV and the plots.
    gimbal::loop::RunOptions opt;
    opt.record_series = true;
    if (tty) {
      opt.progress = [&](double f) {
        std::cerr << fmt::format("\r  {}: {:5.1f}% of {:.0f} s simulated", label, 100.0 * f,
                                 c.scenario.duration_s)
                  << std::flush;
      };
    }
    auto first = gimbal::loop::run_closed_loop(c, opt);
    if (tty) {
      std::cerr << "\r" << std::string(60, ' ') << "\r";
    }
    if (!first) {
      std::cerr << "gimbal-sim: " << label << ": " << first.error() << "\n";
      return 1;
    }
    std::vector<RunSummary> all{first->summary};
    if (runs > 1) {
      gimbal::loop::MonteCarloOptions mc;
      mc.threads = threads;
      if (tty) {
        mc.progress = [&](std::size_t done, std::size_t total) {
          std::cerr << fmt::format("\r  {}: Monte Carlo run {} of {}", label, done + 1, total + 1)
                    << std::flush;
        };
      }
      const std::vector<std::uint64_t> rest(seeds.begin() + 1, seeds.end());
      auto more = gimbal::loop::run_monte_carlo(c, rest, mc);
      if (tty) {
        std::cerr << "\r" << std::string(60, ' ') << "\r";
      }
      if (!more) {
        std::cerr << "gimbal-sim: " << label << ": " << more.error() << "\n";
        return 1;
      }
      all.insert(all.end(), more->begin(), more->end());
    }
    summary[name] = gimbal::loop::mode_json(all);
    const fs::path csv = fs::path(out_dir) / ("series_" + name + ".csv");
    if (!write_file(csv, gimbal::loop::series_csv(first->series))) {
      std::cerr << "gimbal-sim: cannot write " << csv << "\n";
      return 2;
    }
    print_figures(label.c_str(), all);
  }
  // The filter-on figures are also the top-level keys (the product's behaviour), or the
  // filter-off ones when that is all that ran.
  const std::string primary = summary.contains("filter_on") ? "filter_on" : "filter_off";
  for (const auto& [k, v] : summary[primary].items()) {
    if (k != "per_run" && k != "p95" && k != "statistic" && k != "seed" && k != "updates" &&
        k != "saturated_steps") {
      summary[k] = v;
    }
  }
  if (summary[primary].contains("p95")) {
    summary["p95"] = summary[primary]["p95"];
  }
  summary["primary_mode"] = primary;

  const fs::path summary_path = fs::path(out_dir) / "summary.json";
  if (!write_file(summary_path, summary.dump(2) + "\n") ||
      !write_file(fs::path(out_dir) / "effective_config.toml", gimbal::sim::to_toml(config))) {
    std::cerr << "gimbal-sim: cannot write into " << out_dir << "\n";
    return 2;
  }
  std::cout << "\nsummary: " << summary_path.string() << "\n" << std::flush;
  if (!no_plots) {
    const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}'", GIMBAL_PLOT_SCRIPT, out_dir);
    if (std::system(cmd.c_str()) != 0) {  // NOLINT(cert-env33-c): fixed interpreter and script
      std::cerr << "gimbal-sim: plotting failed (needs Debian's python3-matplotlib); the CSV "
                   "series and summary.json are written\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing below is expected to throw (errors are values); a std::bad_alloc or a library's
  // exception still ends the run with a message and status 1 instead of std::terminate.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gimbal-sim: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "gimbal-sim: unknown error\n";
  }
  return 1;
}
