// gimbal-sim: the paper's scenario in closed loop (docs/results.md, docs/config.md).
//
// Exit status: 0 done, 1 a run failed (an error, or its verdict: a diverged filter, the
// elevation joint at 90 deg; loop/verdict.hpp), 2 bad command line or config.
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <iostream>
#include <numeric>
#include <unistd.h>
#include <variant>

#include "can_companion.hpp"
#include "gimbal/closed_loop/monte_carlo.hpp"
#include "gimbal/closed_loop/report.hpp"
#include "gimbal/closed_loop/verdict.hpp"
#include "gimbal/platform/linux/run_program.hpp"
#include "gimbal/scenario/config.hpp"
#include "record_lockstep.hpp"
#include "sim_options.hpp"

namespace {

namespace fs = std::filesystem;
using gimbal::sim::closed_loop::RunSummary;

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

void print_figures(const char* mode, const std::vector<RunSummary>& runs) {
  const bool many = runs.size() > 1;
  const RunSummary s = many ? gimbal::sim::closed_loop::summarize(runs).median : runs.front();
  const RunSummary p = many ? gimbal::sim::closed_loop::summarize(runs).p95 : runs.front();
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
  line("filter attitude error, largest", s.attitude_error_max_deg, p.attitude_error_max_deg, "deg");
  line("elevation joint |theta_m|, largest", s.elevation_max_abs_deg, p.elevation_max_abs_deg,
       "deg");
  line("wall time per run", s.wall_s, p.wall_s, "s");
}

/// The verdict lines of one mode; returns how many of its runs failed.
std::size_t print_verdicts(const std::vector<RunSummary>& runs,
                           const std::vector<gimbal::sim::closed_loop::RunVerdict>& verdicts) {
  constexpr std::size_t kMaxLines = 10;
  std::size_t failed = 0;
  std::size_t flagged = 0;
  std::string lines;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    failed += verdicts[i].failed ? 1U : 0U;
    for (const std::string& r : verdicts[i].reasons) {
      if (++flagged <= kMaxLines) {
        lines += fmt::format("    seed {}: {}\n", runs[i].seed, r);
      }
    }
  }
  if (flagged > kMaxLines) {
    lines += fmt::format("    ... and {} more\n", flagged - kMaxLines);
  }
  std::cout << (failed == 0 ? std::string("  verdict: ok\n")
                            : fmt::format("  verdict: FAILED, {} of {} run{}\n", failed,
                                          runs.size(), runs.size() > 1 ? "s" : ""))
            << lines;
  return failed;
}

int run(int argc, char** argv) {
  auto parsed = gimbal::simcli::parse_sim_options(argc, argv);
  if (const int* status = std::get_if<int>(&parsed)) {
    return *status;
  }
  gimbal::simcli::SimOptions& o = std::get<gimbal::simcli::SimOptions>(parsed);
  const std::string& out_dir = o.out_dir;
  const std::size_t runs = o.runs;
  const bool quiet = o.quiet;
  std::string bias_mode = o.bias_mode;

  auto loaded = gimbal::sim::load_config_files(o.config_paths);
  if (!loaded) {
    std::cerr << "gimbal-sim: config refused:\n" << loaded.error() << "\n";
    return 2;
  }
  gimbal::sim::SimConfig config = *loaded;
  if (o.duration_s) {
    config.scenario.duration_s = *o.duration_s;
  }
  if (o.seed) {
    config.scenario.seed = *o.seed;
  }
  if (auto ok = gimbal::sim::validate_config(config); !ok) {
    std::cerr << "gimbal-sim: config refused:\n" << ok.error() << "\n";
    return 2;
  }
  // Every seed of a Monte Carlo must be valid before the first run starts.
  gimbal::sim::SimConfig last_run = config;
  last_run.scenario.seed = config.scenario.seed + (runs - 1);
  if (auto ok = gimbal::sim::validate_config(last_run); !ok) {
    std::cerr << fmt::format(
        "gimbal-sim: --runs {} from seed {}: the last run's seed is refused:\n{}\n", runs,
        config.scenario.seed, ok.error());
    return 2;
  }
  if (o.print_config) {
    std::cout << gimbal::sim::to_toml(config);
    return 0;
  }
  if (!o.can.interface.empty()) {
    o.can.duration_s = config.scenario.duration_s;
    o.can.quiet = quiet;
    o.can.record_path = o.record_path;
    return gimbal::companion::run_can_companion(config, o.can);
  }
  if (!o.record_path.empty()) {
    if (bias_mode == "both") {
      bias_mode = "on";
    }
    config.scenario.bias_estimation = bias_mode == "on";
    return gimbal::companion::record_lockstep(config, {.path = o.record_path,
                                                       .iface = o.record_iface,
                                                       .out_dir = out_dir,
                                                       .quiet = quiet,
                                                       .tune = o.tune});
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
  summary["scenario"] = o.config_paths.empty()
                            ? std::string("built-in paper scenario")
                            : fmt::format("{}", fmt::join(o.config_paths, " + "));
  summary["duration_s"] = config.scenario.duration_s;
  summary["runs"] = runs;
  summary["first_seed"] = config.scenario.seed;
  summary["closed_loop_bandwidth_hz"] = gimbal::sim::closed_loop::closed_loop_bandwidth_hz(
      config.controller.wn_hz, config.controller.xi);
  summary["design"] = {{"wn_hz", config.controller.wn_hz}, {"xi", config.controller.xi}};

  std::size_t failed_runs = 0;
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
    gimbal::sim::closed_loop::RunOptions opt;
    opt.record_series = true;
    opt.record_inner_truth = o.truth_rates;
    if (tty) {
      opt.progress = [&](double f) {
        std::cerr << fmt::format("\r  {}: {:5.1f}% of {:.0f} s simulated", label, 100.0 * f,
                                 c.scenario.duration_s)
                  << std::flush;
      };
    }
    auto first = gimbal::sim::closed_loop::run_closed_loop(c, opt);
    if (tty) {
      std::cerr << "\r" << std::string(60, ' ') << "\r";
    }
    if (!first) {
      std::cerr << "gimbal-sim: " << label << ": " << first.error() << "\n";
      return 1;
    }
    std::vector<RunSummary> all{first->summary};
    if (runs > 1) {
      gimbal::sim::closed_loop::MonteCarloOptions mc;
      mc.threads = o.threads;
      if (tty) {
        mc.progress = [&](std::size_t done, std::size_t total) {
          std::cerr << fmt::format("\r  {}: Monte Carlo run {} of {}", label, done + 1, total + 1)
                    << std::flush;
        };
      }
      const std::vector<std::uint64_t> rest(seeds.begin() + 1, seeds.end());
      auto more = gimbal::sim::closed_loop::run_monte_carlo(c, rest, mc);
      if (tty) {
        std::cerr << "\r" << std::string(60, ' ') << "\r";
      }
      if (!more) {
        std::cerr << "gimbal-sim: " << label << ": " << more.error() << "\n";
        return 1;
      }
      all.insert(all.end(), more->begin(), more->end());
    }
    summary[name] = gimbal::sim::closed_loop::mode_json(all);
    std::vector<gimbal::sim::closed_loop::RunVerdict> verdicts;
    for (const RunSummary& r : all) {
      verdicts.push_back(gimbal::sim::closed_loop::judge(r, config.verdict));
    }
    summary[name]["verdict"] = gimbal::sim::closed_loop::verdicts_json(verdicts, config.verdict);
    if (summary[name].contains("per_run")) {
      for (std::size_t i = 0; i < all.size(); ++i) {
        summary[name]["per_run"][i]["verdict"] =
            gimbal::sim::closed_loop::verdict_json(verdicts[i]);
      }
    } else {
      summary[name]["verdict"]["reasons"] = verdicts.front().reasons;
    }
    const fs::path csv = fs::path(out_dir) / ("series_" + name + ".csv");
    if (!write_file(csv, gimbal::sim::closed_loop::series_csv(first->series))) {
      std::cerr << "gimbal-sim: cannot write " << csv << "\n";
      return 2;
    }
    const fs::path rates = fs::path(out_dir) / ("truth_rates_" + name + ".csv");
    if (o.truth_rates &&
        !write_file(rates, gimbal::sim::closed_loop::inner_truth_csv(first->inner_truth))) {
      std::cerr << "gimbal-sim: cannot write " << rates << "\n";
      return 2;
    }
    print_figures(label.c_str(), all);
    failed_runs += print_verdicts(all, verdicts);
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
  summary["verdict"] = {{"ok", failed_runs == 0}, {"failed_runs", failed_runs}};

  const fs::path summary_path = fs::path(out_dir) / "summary.json";
  if (!write_file(summary_path, summary.dump(2) + "\n") ||
      !write_file(fs::path(out_dir) / "effective_config.toml", gimbal::sim::to_toml(config))) {
    std::cerr << "gimbal-sim: cannot write into " << out_dir << "\n";
    return 2;
  }
  std::cout << "\nsummary: " << summary_path.string() << "\n" << std::flush;
  if (!o.no_plots) {
    // An argument vector, never a shell: the folder name reaches the script as it was given.
    const std::vector<std::string> plot{"/usr/bin/python3", GIMBAL_PLOT_SCRIPT, out_dir};
    const auto rc = gimbal::platform::linux_os::run_program(plot);
    if (!rc || *rc != 0) {
      std::cerr << "gimbal-sim: plotting failed ("
                << (rc ? fmt::format("the plot script exited {}", *rc) : rc.error().message)
                << "; it needs Debian's python3-matplotlib); the CSV series and summary.json "
                   "are written\n";
    }
  }
  if (failed_runs > 0) {
    std::cerr << fmt::format(
        "gimbal-sim: {} run{} failed (a diverged filter or the elevation joint at 90 deg): see "
        "\"verdict\" in {}\n",
        failed_runs, failed_runs > 1 ? "s" : "", summary_path.string());
    return 1;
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
