// gimbal-replay: lock-step replay of CAN captures (docs/tools/replay.md).
//
//   gimbal-replay estimator CAPTURE [--config F] [--out DIR] [--golden F | --write-golden F]
//       the firmware's estimator again on the capture's INS frames and estimator inputs
//   gimbal-replay motion CAPTURE [--config F] [--out DIR] [--duration S]
//       the capture's INS frames as the simulated vehicle motion, in closed loop
//   gimbal-replay telemetry CAPTURE [--out DIR] [--check-converged SIGMA]
//       the gimbal's telemetry in a capture, decoded (telemetry.csv), and optionally checked
//   gimbal-replay retime CAPTURE --start-at UNIX_S --out FILE
//       the capture moved to a new scenario epoch on this machine's clock, for canplayer
//
// Exit status: 0 done; 1 the replay failed (a file it could not write, a plot that failed is
// only reported); 2 bad command line, config or capture (a capture that gives no estimate or
// that the replay could not follow to its end); 3 a check failed (golden file, convergence).
// The command line: replay_options.hpp.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "gimbal/capture/metadata.hpp"
#include "gimbal/capture/writer.hpp"
#include "gimbal/closed_loop/report.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/run_program.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "gimbal/replay/motion_replay.hpp"
#include "gimbal/replay/retime.hpp"
#include "gimbal/replay/state_history.hpp"
#include "gimbal/replay/telemetry.hpp"
#include "gimbal/scenario/config.hpp"
#include "replay_options.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gimbal;  // NOLINT(google-build-using-namespace): a main file

using Common = replaycli::ReplayOptions;

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    return std::nullopt;
  }
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::expected<hostcfg::HostConfig, std::string> load_config(const std::string& path) {
  return path.empty() ? hostcfg::default_host_config() : hostcfg::load_host_config_file(path);
}

std::expected<replay::LoadedCapture, std::string> load(const std::string& path) {
  auto c = replay::load_capture_file(path);
  if (c) {
    replay::find_clock_offset(*c);
  }
  return c;
}

nlohmann::json input_json(const replay::InputReport& r) {
  nlohmann::json kinds = nlohmann::json::object();
  for (std::size_t k = 0; k < capture::kLineKindCount; ++k) {
    if (r.lines.count[k] > 0) {
      const auto kind = static_cast<capture::LineKind>(k);
      kinds[std::string(capture::to_string(kind))] = {{"count", r.lines.count[k]},
                                                      {"first_line", r.lines.first_line[k]}};
    }
  }
  auto rx = [](const drivers::can::RxCounters& c) {
    return nlohmann::json{{"accepted", c.accepted},
                          {"rejected", c.rejected()},
                          {"bad_crc", c.bad_crc},
                          {"wrong_length", c.wrong_length},
                          {"counter", c.invalid_counter + c.repeated_counter + c.counter_jump},
                          {"out_of_range", c.out_of_range},
                          {"stale", c.stale},
                          {"future", c.future},
                          {"frames_lost", c.frames_lost}};
  };
  return {{"lines", r.lines.lines},
          {"lines_rejected", r.lines.rejected()},
          {"line_kinds", kinds},
          {"data_frames", r.data_frames},
          {"unknown_ids", r.unknown_ids},
          {"remote_error_fd_frames", r.not_classic},
          {"ins_frames", rx(r.ins_rx)},
          {"gimbal_frames", rx(r.host_rx)},
          {"metadata", r.metadata_source},
          {"metadata_bad_lines", r.metadata_bad_lines},
          {"clock_offset_us", r.clock_offset_us},
          {"clock_source", r.clock_source},
          {"clock_steps", r.clock_segments.empty() ? 0 : r.clock_segments.size() - 1},
          {"clock_outliers", r.clock_outliers}};
}

constexpr std::string_view kRecordedCsvHeader = "t_s,bias_x_deg_h,bias_y_deg_h,bias_z_deg_h\n";

void append_recorded_csv_row(std::string& out, const replay::RecordedEstimate& e) {
  fmt::format_to(std::back_inserter(out), "{:.6f},{:.6f},{:.6f},{:.6f}\n", e.t_s, e.bias_deg_h[0],
                 e.bias_deg_h[1], e.bias_deg_h[2]);
}

/// An output file written while the replay runs (streaming: the rows are not kept): into
/// NAME.partial, renamed NAME by commit() when the replay is done, removed if it is not
/// (a replay that fails leaves no outputs, as when they were written at the end).
class StreamedFile {
 public:
  StreamedFile() = default;
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;
  ~StreamedFile() { discard(); }

  bool open(const fs::path& path) {
    path_ = path;
    partial_ = path;
    partial_ += ".partial";
    f_.open(partial_, std::ios::binary | std::ios::trunc);
    buffer_.reserve(kFlushBytes + 4096);
    return static_cast<bool>(f_);
  }
  [[nodiscard]] bool is_open() const { return f_.is_open(); }
  /// Appends to the buffer; written out every kFlushBytes.
  std::string& buffer() { return buffer_; }
  void flush_if_full() {
    if (buffer_.size() >= kFlushBytes) {
      f_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
      buffer_.clear();
    }
  }
  bool commit() {
    f_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    f_.close();
    std::error_code ec;
    if (!f_ || (fs::rename(partial_, path_, ec), ec)) {
      discard();
      return false;
    }
    partial_.clear();
    return true;
  }
  void discard() {
    if (f_.is_open()) {
      f_.close();
    }
    if (!partial_.empty()) {
      std::error_code ec;
      fs::remove(partial_, ec);
      partial_.clear();
    }
  }

 private:
  static constexpr std::size_t kFlushBytes = 1U << 20;
  fs::path path_;
  fs::path partial_;
  std::ofstream f_;
  std::string buffer_;
};

void outputs_written(const Common& o, const std::vector<std::string>& names);

/// With --out: writes each (file name, text) into the folder, then with --plots the PNGs
/// (tools/plot/gimbal-plot). False when a file cannot be written (the caller exits 2).
bool write_outputs(const Common& o,
                   std::initializer_list<std::pair<const char*, std::string>> files) {
  if (o.out_dir.empty()) {
    return true;
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  const fs::path d(o.out_dir);
  std::vector<std::string> names;
  for (const auto& [name, text] : files) {
    if (ec || !write_file(d / name, text)) {
      std::cerr << "gimbal-replay: cannot write into " << o.out_dir << "\n";
      return false;
    }
    names.emplace_back(name);
  }
  outputs_written(o, names);
  return true;
}

/// The --out folder's files are written: says so, then with --plots the PNGs.
void outputs_written(const Common& o, const std::vector<std::string>& names) {
  if (!o.quiet) {
    std::cout << "  written into " << o.out_dir << ":";
    for (const std::string& f : names) {
      std::cout << " " << f;
    }
    std::cout << "\n";
  }
  if (o.plots) {
    // An argument vector, no shell: the folder name reaches the script as it is.
    const std::vector<std::string> args = {"/usr/bin/python3", GIMBAL_PLOT_SCRIPT, o.out_dir,
                                           "--out", o.out_dir};
    const auto rc = platform::linux_os::run_program(args);
    if (!rc) {
      std::cerr << "gimbal-replay: plotting failed: " << rc.error().message << "\n";
    } else if (*rc != 0) {
      std::cerr << "gimbal-replay: plotting failed (exit " << *rc
                << "; needs python3-matplotlib)\n";
    }
  }
}

/// The estimator replay's growing outputs, written as the replay makes them (streaming,
/// docs/tools/replay.md "Streaming"): states.csv, history.csv and recorded.csv with --out, the
/// history into --write-golden and against --golden; nothing of them is kept.
class EstimatorOutputs {
 public:
  EstimatorOutputs(const Common& o, std::optional<std::string> golden)
      : o_(o), sampler_(o.interval_s) {
    if (golden) {
      comparer_.emplace(std::move(*golden));
    }
  }
  EstimatorOutputs(const EstimatorOutputs&) = delete;
  EstimatorOutputs& operator=(const EstimatorOutputs&) = delete;
  ~EstimatorOutputs() { discard(); }

  /// Opens the files; false (said on stderr) when one cannot be.
  bool open() {
    if (!o_.write_golden.empty()) {
      if (!golden_out_.open(o_.write_golden)) {
        std::cerr << "gimbal-replay: cannot write " << o_.write_golden << "\n";
        return false;
      }
      golden_out_.buffer() += replay::history_csv_header();
    }
    if (o_.out_dir.empty()) {
      return true;
    }
    std::error_code ec;
    created_dir_ = !fs::exists(o_.out_dir, ec);
    fs::create_directories(o_.out_dir, ec);
    const fs::path d(o_.out_dir);
    if (ec || !states_.open(d / "states.csv") || !history_.open(d / "history.csv") ||
        !recorded_.open(d / "recorded.csv")) {
      std::cerr << "gimbal-replay: cannot write into " << o_.out_dir << "\n";
      return false;
    }
    states_.buffer() += replay::states_csv_header();
    history_.buffer() += replay::history_csv_header();
    recorded_.buffer() += kRecordedCsvHeader;
    return true;
  }

  replay::EstimatorSinks sinks() {
    replay::EstimatorSinks s;
    s.state = [this](const replay::StateRecord& r) { state(r); };
    if (recorded_.is_open()) {
      s.recorded = [this](const replay::RecordedEstimate& e) {
        append_recorded_csv_row(recorded_.buffer(), e);
        recorded_.flush_if_full();
      };
    }
    return s;
  }

  [[nodiscard]] std::optional<replay::HistoryDiff> golden() const {
    return comparer_ ? std::optional(comparer_->finish()) : std::nullopt;
  }
  bool commit_golden() { return golden_out_.commit(); }
  bool commit_out() { return states_.commit() && history_.commit() && recorded_.commit(); }
  /// The replay failed: no outputs (the --out folder too, if it made it and it is empty).
  void discard() {
    golden_out_.discard();
    states_.discard();
    history_.discard();
    recorded_.discard();
    if (created_dir_) {
      std::error_code ec;
      fs::remove(o_.out_dir, ec);  // only when empty
      created_dir_ = false;
    }
  }
  void keep_dir() { created_dir_ = false; }

 private:
  void state(const replay::StateRecord& r) {
    if (states_.is_open()) {
      replay::append_states_csv_row(states_.buffer(), r);
      states_.flush_if_full();
    }
    if (!sampler_.take(r)) {
      return;
    }
    row_.clear();
    replay::append_history_csv_row(row_, r);
    if (history_.is_open()) {
      history_.buffer() += row_;
      history_.flush_if_full();
    }
    if (golden_out_.is_open()) {
      golden_out_.buffer() += row_;
      golden_out_.flush_if_full();
    }
    if (comparer_) {
      comparer_->row(std::string_view(row_).substr(0, row_.size() - 1));
    }
  }

  const Common& o_;
  replay::HistorySampler sampler_;
  std::optional<replay::HistoryComparer> comparer_;
  StreamedFile golden_out_, states_, history_, recorded_;
  std::string row_;
  bool created_dir_ = false;
};

int run_estimator(const Common& o) {
  const std::string& golden = o.golden;
  const std::string& write_golden = o.write_golden;
  const double interval_s = o.interval_s;
  const auto wall0 = std::chrono::steady_clock::now();
  auto hc = load_config(o.config);
  if (!hc) {
    std::cerr << "gimbal-replay: " << hc.error() << "\n";
    return 2;
  }
  fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(*hc);
  fw::apply_derived(fc);
  // Pass 1: the lines, the frames' count, the header and the clock segments, no frame kept.
  auto cap = replay::scan_capture_file(o.capture);
  if (!cap) {
    std::cerr << "gimbal-replay: " << cap.error() << "\n";
    return 2;
  }
  std::optional<std::string> golden_text;
  if (!golden.empty()) {
    golden_text = read_file(golden);
    if (!golden_text) {
      std::cerr << "gimbal-replay: cannot read the golden file " << golden << "\n";
      return 2;
    }
  }
  EstimatorOutputs outputs(o, std::move(golden_text));
  if (!outputs.open()) {
    return 2;
  }
  // Pass 2: frame by frame through the replay, each state into the outputs.
  std::ifstream again(o.capture, std::ios::binary);
  if (!again) {
    std::cerr << "gimbal-replay: cannot read " << o.capture << "\n";
    return 2;
  }
  auto res = replay::replay_estimator_stream(again, *cap, fc, outputs.sinks());
  if (!res) {
    // The capture cannot give an estimate: bad input (docs/tools/replay.md, "Exit status").
    outputs.discard();
    std::cerr << "gimbal-replay: " << o.capture << ": " << res.error() << "\n"
              << cap->report.text();
    return 2;
  }
  replay::EstimatorReplayResult& r = *res;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const replay::StateRecord* last = r.last_state ? &*r.last_state : nullptr;
  const double span_s = last != nullptr ? last->t_s : 0.0;

  nlohmann::json j;
  j["capture"] = o.capture;
  j["header"] = cap->header.values;
  j["input"] = input_json(r.input);
  j["steps"] = r.steps;
  j["span_s"] = span_s;
  j["incomplete_steps"] = r.incomplete_steps;
  j["step_time_gaps"] = r.step_time_gaps;
  j["frames_before_zero"] = r.frames_before_zero;
  j["ins_samples"] = r.ins_samples;
  j["ins_unusable"] = r.ins_unusable;
  j["aligns"] = r.aligns;
  j["divergence_realigns"] = r.divergence_realigns;
  j["fused"] = r.fused;
  j["gated"] = r.gated;
  j["too_old"] = r.too_old;
  j["fused_agree_steps"] = r.fused_agree;
  j["fused_disagree_steps"] = r.fused_disagree;
  j["steps_not_after"] = r.steps_not_after;
  j["singular_elevation_steps"] = r.singular_steps;
  j["beyond_elevation_limit_steps"] = r.beyond_elevation_limit;
  j["problems"] = r.problems;
  if (last != nullptr) {
    j["final"] = {
        {"aligned", last->aligned},
        {"attitude_deg", {last->roll_deg, last->pitch_deg, last->yaw_deg}},
        {"bias_deg_h", {last->bias_deg_h[0], last->bias_deg_h[1], last->bias_deg_h[2]}},
        {"bias_sigma_deg_h",
         {last->bias_sigma_deg_h[0], last->bias_sigma_deg_h[1], last->bias_sigma_deg_h[2]}}};
  }
  if (r.vs_recorded_count > 0) {
    j["vs_recorded"] = {
        {"frames", r.vs_recorded_count},
        {"bias_rms_deg_h",
         {r.vs_recorded_rms_deg_h[0], r.vs_recorded_rms_deg_h[1], r.vs_recorded_rms_deg_h[2]}},
        {"bias_max_deg_h",
         {r.vs_recorded_max_deg_h[0], r.vs_recorded_max_deg_h[1], r.vs_recorded_max_deg_h[2]}}};
  }
  if (auto tb = cap->header.values.find("true_dtg_bias_deg_h");
      tb != cap->header.values.end() && last != nullptr) {
    double by = 0.0;
    double bz = 0.0;
    if (std::sscanf(tb->second.c_str(), "%lf,%lf", &by, &bz) == 2) {
      j["truth"] = {{"dtg_bias_deg_h", {by, bz}},
                    {"bias_error_deg_h", {last->bias_deg_h[1] - by, last->bias_deg_h[2] - bz}}};
    }
  }
  j["wall_s"] = r.wall_s;

  if (!o.quiet) {
    std::cout << fmt::format("gimbal-replay estimator: {}\n", o.capture);
    std::cout << r.input.text();
    std::cout << fmt::format(
        "  {} estimator steps over {:.2f} s ({} incomplete, {} time gaps); {} INS samples ({} "
        "unusable)\n  alignments {} ({} after a divergence), fused {}, gated {}, too old {}; "
        "fused-or-not agrees with GMB_EstIns in {} of {} steps\n",
        r.steps, span_s, r.incomplete_steps, r.step_time_gaps, r.ins_samples, r.ins_unusable,
        r.aligns, r.divergence_realigns, r.fused, r.gated, r.too_old, r.fused_agree,
        r.fused_agree + r.fused_disagree);
    if (r.beyond_elevation_limit > 0) {
      std::cout << fmt::format(
          "  {} steps with the elevation beyond controller.max_elevation_deg ({:.1f} deg), "
          "first at line {}\n",
          r.beyond_elevation_limit, fc.controller.max_elevation_rad / est::units::kDeg,
          r.beyond_elevation_first_line);
    }
    if (last != nullptr) {
      std::cout << fmt::format(
          "  final bias [deg/h] x {:.3f} y {:.3f} z {:.3f} (sigma y {:.3f} z {:.3f}){}\n",
          last->bias_deg_h[0], last->bias_deg_h[1], last->bias_deg_h[2], last->bias_sigma_deg_h[1],
          last->bias_sigma_deg_h[2],
          r.problems.empty() ? "" : " - NOT the whole capture's: see the problems below");
    }
    if (r.vs_recorded_count > 0) {
      std::cout << fmt::format(
          "  against the gimbal's GMB_TlmBias ({} frames): RMS x {:.3f} y {:.3f} z {:.3f}, max "
          "{:.3f} / {:.3f} / {:.3f} deg/h\n",
          r.vs_recorded_count, r.vs_recorded_rms_deg_h[0], r.vs_recorded_rms_deg_h[1],
          r.vs_recorded_rms_deg_h[2], r.vs_recorded_max_deg_h[0], r.vs_recorded_max_deg_h[1],
          r.vs_recorded_max_deg_h[2]);
    }
    if (j.contains("truth")) {
      std::cout << fmt::format(
          "  against the simulated truth: bias error y {:.3f} z {:.3f} deg/h\n",
          j["truth"]["bias_error_deg_h"][0].get<double>(),
          j["truth"]["bias_error_deg_h"][1].get<double>());
    }
    std::cout << fmt::format("  wall time {:.3f} s\n", r.wall_s);
  }
  for (const std::string& p : r.problems) {
    std::cerr << "gimbal-replay: " << o.capture << ": " << p << "\n";
  }

  int rc = 0;
  if (!write_golden.empty()) {
    if (!outputs.commit_golden()) {
      std::cerr << "gimbal-replay: cannot write " << write_golden << "\n";
      return 2;
    }
    if (!o.quiet) {
      std::cout << "  golden file written: " << write_golden << "\n";
    }
  }
  if (const std::optional<replay::HistoryDiff> d = outputs.golden()) {
    j["golden"] = {
        {"file", golden}, {"same", d->same}, {"rows", d->rows_compared}, {"message", d->message}};
    if (d->same) {
      std::cout << fmt::format("  golden {}: the same ({} rows, every {} s)\n", golden,
                               d->rows_compared, interval_s);
    } else {
      std::cout << fmt::format("  golden {}: DIFFERENT: {}\n", golden, d->message);
      rc = 3;
    }
  }
  if (!o.out_dir.empty()) {
    if (!outputs.commit_out() ||
        !write_file(fs::path(o.out_dir) / "summary.json", j.dump(2) + "\n")) {
      std::cerr << "gimbal-replay: cannot write into " << o.out_dir << "\n";
      return 2;
    }
    outputs.keep_dir();
    outputs_written(o, {"states.csv", "history.csv", "recorded.csv", "summary.json"});
  }
  // A capture the replay could not follow to its end is bad input, whatever the golden file.
  return r.problems.empty() ? rc : 2;
}

int run_motion(const Common& o) {
  const double duration_s = o.duration_s;
  const double window_s = o.window_s;
  auto hc = load_config(o.config);
  if (!hc) {
    std::cerr << "gimbal-replay: " << hc.error() << "\n";
    return 2;
  }
  // The world's sections too: the motion replay runs the simulated gimbal on the track.
  auto world = o.config.empty() ? std::expected<sim::SimConfig, std::string>(sim::default_config())
                                : sim::load_config_file(o.config);
  if (!world) {
    std::cerr << "gimbal-replay: " << world.error() << "\n";
    return 2;
  }
  // Streaming (docs/tools/replay.md, "Streaming"): pass 1 the clock, pass 2 the INS samples;
  // no frame is kept, only the samples the track is made of.
  auto cap = replay::scan_capture_file(o.capture);
  if (!cap) {
    std::cerr << "gimbal-replay: " << cap.error() << "\n";
    return 2;
  }
  std::ifstream again(o.capture, std::ios::binary);
  if (!again) {
    std::cerr << "gimbal-replay: cannot read " << o.capture << "\n";
    return 2;
  }
  sim::TrackOptions to;
  if (window_s >= 0.0) {
    to.smoothing_window_s = window_s;
  }
  auto res = replay::replay_motion(replay::motion_input(again, *cap), *world, duration_s, to);
  if (!res) {
    std::cerr << "gimbal-replay: " << o.capture << ": " << res.error() << "\n"
              << cap->report.text();
    return 2;  // no track in the capture: bad input
  }
  const replay::MotionReplayResult& r = *res;
  const sim::TrackFit& fit = r.track->fit();
  cap->report.ins_rx = r.ins_rx;
  nlohmann::json j;
  j["capture"] = o.capture;
  j["input"] = input_json(cap->report);
  j["ins_samples"] = r.samples;
  j["ins_unusable"] = r.unusable;
  j["duration_s"] = r.duration_s;
  j["track"] = {
      {"begin_s", r.track->begin_s()},
      {"end_s", r.track->end_s()},
      {"period_s", fit.period_s},
      {"window_points", fit.window_points},
      {"residual_rms_deg",
       {fit.residual_rms_roll_rad / est::units::kDeg, fit.residual_rms_pitch_rad / est::units::kDeg,
        fit.residual_rms_heading_rad / est::units::kDeg}},
      {"ins_rate_consistency_rms_deg_s",
       {r.rate_consistency_rms_deg_s[0], r.rate_consistency_rms_deg_s[1],
        r.rate_consistency_rms_deg_s[2]}}};
  j["filter_on"] = sim::closed_loop::mode_json({r.filter_on.summary});
  j["filter_off"] = sim::closed_loop::mode_json({r.filter_off.summary});
  const sim::closed_loop::RunSummary& on = r.filter_on.summary;
  const sim::closed_loop::RunSummary& off = r.filter_off.summary;
  if (!o.quiet) {
    std::cout << fmt::format("gimbal-replay motion: {}\n", o.capture) << cap->report.text();
    std::cout << fmt::format(
        "  {} INS samples ({} unusable) -> track {:.3f} .. {:.3f} s at {:.4f} s, smoothing {} "
        "points; INS rates vs the track's RMS p {:.4f} q {:.4f} r {:.4f} deg/s\n",
        r.samples, r.unusable, r.track->begin_s(), r.track->end_s(), fit.period_s,
        fit.window_points, r.rate_consistency_rms_deg_s[0], r.rate_consistency_rms_deg_s[1],
        r.rate_consistency_rms_deg_s[2]);
    auto line = [](const char* name, double a, double b, const char* unit) {
      std::cout << fmt::format("  {:<34} {:>10.4f} {:>10.4f} {}\n", name, a, b, unit);
    };
    std::cout << fmt::format("  {:<34} {:>10} {:>10}\n",
                             "closed loop, recorded motion:", "filter on", "off");
    line("sight-line drift total", on.los_drift_total_deg, off.los_drift_total_deg, "deg");
    line("sight-line drift max over run", on.los_drift_max_deg, off.los_drift_max_deg, "deg");
    line("bias error RMS y", on.bias_error_rms_y_deg_h, off.bias_error_rms_y_deg_h, "deg/h");
    line("bias error RMS z", on.bias_error_rms_z_deg_h, off.bias_error_rms_z_deg_h, "deg/h");
    line("sight-line jitter RMS (> 5 Hz)", on.los_jitter_rms_urad, off.los_jitter_rms_urad, "urad");
    line("wall time", on.wall_s, off.wall_s, "s");
  }
  if (!write_outputs(
          o, {{"summary.json", j.dump(2) + "\n"},
              {"series_filter_on.csv", sim::closed_loop::series_csv(r.filter_on.series)},
              {"series_filter_off.csv", sim::closed_loop::series_csv(r.filter_off.series)}})) {
    return 2;
  }
  return 0;
}

int run_telemetry(const Common& o) {
  const double check_sigma = o.check_sigma;
  const double min_reduction = o.min_reduction;
  const bool check_running = o.check_running;
  const bool realtime_capture = o.realtime_capture;
  auto cap = load(o.capture);
  if (!cap) {
    std::cerr << "gimbal-replay: " << cap.error() << "\n";
    return 2;
  }
  if (realtime_capture) {
    // candump stamps with CLOCK_REALTIME; the INS time tags are on CLOCK_MONOTONIC of this boot.
    const std::int64_t off_us = platform::linux_os::realtime_minus_monotonic_ns() / 1000;
    for (replay::LoadedCapture::Frame& f : cap->frames) {
      f.time_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.time_us) - off_us);
    }
  }
  const replay::TelemetryResult t = replay::decode_telemetry(*cap);
  if (t.rows.empty()) {
    std::cerr << "gimbal-replay: " << o.capture
              << ": no GMB_TlmStatus frame passed the receiver's checks: no telemetry to decode\n"
              << t.input.text();
    return 2;
  }
  nlohmann::json j;
  j["capture"] = o.capture;
  j["input"] = input_json(t.input);
  j["status_rows"] = t.rows.size();
  j["ins_frames"] = t.ins_frames;
  j["ins_age_us"] = {
      {"min", t.ins_age_min_us}, {"mean", t.ins_age_mean_us}, {"max", t.ins_age_max_us}};
  if (!t.rows.empty()) {
    const replay::TelemetryRow& f = t.rows.front();
    const replay::TelemetryRow& l = t.rows.back();
    j["span_s"] = l.t_s - f.t_s;
    j["final"] = {
        {"mode", l.mode},
        {"aligned", l.aligned},
        {"bias_deg_h", {l.bias_deg_h[0], l.bias_deg_h[1], l.bias_deg_h[2]}},
        {"bias_sigma_deg_h", {l.bias_sigma_deg_h[0], l.bias_sigma_deg_h[1], l.bias_sigma_deg_h[2]}},
        {"inner_exec_max_us", l.inner_exec_max_us},
        {"inner_late_max_us", l.inner_late_max_us},
        {"overruns_mod256", l.overruns}};
  }
  if (!o.quiet) {
    std::cout << fmt::format("gimbal-replay telemetry: {}\n", o.capture) << t.input.text();
    std::cout << fmt::format(
        "  {} GMB_TlmStatus rows; {} INS frames, bus time - validity "
        "{:.0f} / {:.0f} / {:.0f} us (min / mean / max)\n",
        t.rows.size(), t.ins_frames, t.ins_age_min_us, t.ins_age_mean_us, t.ins_age_max_us);
    const std::size_t n = t.rows.size();
    const std::size_t step = std::max<std::size_t>(1, n / 10);
    for (std::size_t i = 0; i < n; i += step) {
      const replay::TelemetryRow& r = t.rows[i];
      std::cout << fmt::format(
          "  t {:7.2f} s  mode {} aligned {}  bias y {:8.2f} z {:8.2f}  sigma y {:8.2f} z {:8.2f} "
          "deg/h  inner exec max {:6.1f} us late max {:7.1f} us\n",
          r.t_s, r.mode, r.aligned ? 1 : 0, r.bias_deg_h[1], r.bias_deg_h[2], r.bias_sigma_deg_h[1],
          r.bias_sigma_deg_h[2], r.inner_exec_max_us, r.inner_late_max_us);
    }
  }
  int rc = 0;
  if (check_running && check_sigma <= 0.0) {
    const std::vector<std::string> fails = replay::check_running(t);
    j["check"] = {{"running", true}, {"failures", fails}};
    for (const std::string& f : fails) {
      std::cout << "  check: FAIL: " << f << "\n";
    }
    if (fails.empty()) {
      std::cout << "  check: PASS (STABILIZE and aligned, for at least 1 s)\n";
    }
    rc = fails.empty() ? 0 : 3;
  }
  if (check_sigma > 0.0) {
    const std::vector<std::string> fails = replay::check_converged(
        t, {.max_sigma_deg_h = check_sigma, .min_reduction = min_reduction});
    j["check"] = {
        {"max_sigma_deg_h", check_sigma}, {"min_reduction", min_reduction}, {"failures", fails}};
    for (const std::string& f : fails) {
      std::cout << "  check: FAIL: " << f << "\n";
    }
    if (fails.empty()) {
      std::cout << fmt::format(
          "  check: PASS (STABILIZE, aligned, bias sigmas below {:.1f} deg/h "
          "and {:g}x below the first)\n",
          check_sigma, min_reduction);
    }
    rc = fails.empty() ? 0 : 3;
  }
  if (!write_outputs(o, {{"telemetry.csv", replay::telemetry_csv(t.rows)},
                         {"telemetry.json", j.dump(2) + "\n"}})) {
    return 2;
  }
  return rc;
}

int run_retime(const Common& o) {
  const std::string& capture_path = o.capture;
  const std::string& out_path = o.out_dir;
  const double start_at = o.start_at_unix_s;
  const bool keep_all = o.keep_all;
  const double lead_s = o.lead_s;
  const std::string& iface = o.iface;
  auto cap = load(capture_path);
  if (!cap) {
    std::cerr << "gimbal-replay: " << cap.error() << "\n";
    return 2;
  }
  const std::optional<double> old_epoch = cap->header.number("scenario_epoch_us");
  if (!old_epoch || *old_epoch < 0.0) {
    std::cerr
        << "gimbal-replay: " << capture_path << " has no scenario_epoch_us in its metadata ("
        << capture::metadata_path(capture_path)
        << ", or a legacy '# gimbal:' line): record it with gimbal-sim or gimbal-fw --record\n";
    return 2;
  }
  replay::RetimeOptions ro;
  ro.old_epoch_us = static_cast<std::uint64_t>(*old_epoch);
  ro.new_epoch_us = platform::linux_os::monotonic_ns_of_unix_s(start_at) / 1000U;
  if (ro.new_epoch_us == 0) {
    std::cerr << fmt::format(
        "gimbal-replay: --start-at {}: not a time of this machine's boot (CLOCK_MONOTONIC "
        "started at Unix {:.0f}); canplayer plays on this boot's clock\n",
        start_at, 1e-9 * static_cast<double>(platform::linux_os::realtime_minus_monotonic_ns()));
    return 2;
  }
  if (lead_s >= 0.0 && !cap->frames.empty()) {
    // The lead-in is stamped now + lead_s and canplayer plays every frame at its distance from
    // it: a first frame before the lead-in would make the file go back in time.
    const std::int64_t first_us = static_cast<std::int64_t>(cap->frames.front().time_us) +
                                  static_cast<std::int64_t>(ro.new_epoch_us) -
                                  static_cast<std::int64_t>(ro.old_epoch_us);
    const auto lead_us = static_cast<std::int64_t>(
        (platform::linux_os::monotonic_ns() + static_cast<std::uint64_t>(lead_s * 1e9)) / 1000U);
    if (first_us < lead_us) {
      std::cerr << fmt::format(
          "gimbal-replay: --start-at {}: the capture's first frame would be {:.3f} s before the "
          "lead-in frame (now + --lead-in {} s): give a start time at least that much later\n",
          start_at, 1e-6 * static_cast<double>(lead_us - first_us), lead_s);
      return 2;
    }
  }
  ro.keep_all = keep_all;
  ro.iface = iface;
  const replay::RetimeResult r = replay::retime(*cap, ro);
  std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
  std::ofstream meta(capture::metadata_path(out_path), std::ios::binary | std::ios::trunc);
  meta << capture::kMetadataBanner
       << "source=gimbal-replay-retime scenario_epoch_us=" << ro.new_epoch_us << "\n";
  if (!meta) {
    std::cerr << "gimbal-replay: cannot write " << capture::metadata_path(out_path) << "\n";
    return 2;
  }
  if (lead_s >= 0.0) {
    // canplayer sends the lead-in at once and every other frame at its distance from it. The
    // lead-in is stamped now, as late as possible (the retimed lines are ready), plus the time
    // canplayer is expected to take to start (--lead-in).
    hal::CanFrame lead;
    lead.id = replay::kLeadInId;
    lead.rx_time_ns = platform::linux_os::monotonic_ns() + static_cast<std::uint64_t>(lead_s * 1e9);
    capture::CaptureWriter w(out, iface);
    (void)w.write(lead);
  }
  out << r.log;
  if (!out) {
    std::cerr << "gimbal-replay: cannot write " << out_path << "\n";
    return 2;
  }
  std::cout << fmt::format(
      "gimbal-replay retime: {} frames ({} INS time tags moved by {:+.6f} s), {} of the "
      "gimbal's own dropped, {} refused -> {}\n",
      r.frames, r.retagged,
      (static_cast<double>(ro.new_epoch_us) - static_cast<double>(ro.old_epoch_us)) * 1e-6,
      r.dropped, r.refused, out_path);
  if (r.frames == 0) {
    std::cerr << "gimbal-replay: " << capture_path << ": no frame to retime\n"
              << cap->report.text();
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  auto parsed = replaycli::parse_replay_options(argc, argv);
  if (const int* status = std::get_if<int>(&parsed)) {
    return *status;
  }
  const replaycli::ReplayOptions& o = std::get<replaycli::ReplayOptions>(parsed);
  try {
    switch (o.command) {
      case replaycli::Command::kEstimator:
        return run_estimator(o);
      case replaycli::Command::kMotion:
        return run_motion(o);
      case replaycli::Command::kTelemetry:
        return run_telemetry(o);
      case replaycli::Command::kRetime:
        return run_retime(o);
    }
  } catch (const std::exception& e) {
    std::cerr << "gimbal-replay: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
