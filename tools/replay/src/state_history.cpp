#include "gimbal/replay/state_history.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <iterator>
#include <sstream>
#include <utility>

namespace gimbal::replay {

namespace {

constexpr std::string_view kHistoryHeaderLine =
    "t_s,roll_deg,pitch_deg,yaw_deg,bias_x_deg_h,bias_y_deg_h,bias_z_deg_h,sigma_y_deg_h,"
    "sigma_z_deg_h,aligned\n";
constexpr std::string_view kHistoryHeader =
    kHistoryHeaderLine.substr(0, kHistoryHeaderLine.size() - 1);
constexpr std::size_t kColumns = 10;
/// Which tolerance applies to each column: 0 time, 1 angle, 2 bias, 3 flag.
constexpr int kKind[kColumns] = {0, 1, 1, 1, 2, 2, 2, 2, 2, 3};

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = line.find(sep, start);
    out.push_back(line.substr(start, p == std::string_view::npos ? p : p - start));
    if (p == std::string_view::npos) {
      return out;
    }
    start = p + 1;
  }
}

bool parse(std::string_view s, double& v) {
  while (!s.empty() && s.front() == ' ') {
    s.remove_prefix(1);
  }
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines = split(text, '\n');
  while (!lines.empty() && lines.back().empty()) {
    lines.pop_back();
  }
  return lines;
}

}  // namespace

std::string_view states_csv_header() {
  return "t_s,step_time_us,aligned,roll_deg,pitch_deg,yaw_deg,bias_x_deg_h,bias_y_deg_h,"
         "bias_z_deg_h,sigma_x_deg_h,sigma_y_deg_h,sigma_z_deg_h,att_sigma_x_deg,att_sigma_y_deg,"
         "att_sigma_z_deg,nis,fused,gated,recorded_fused\n";
}

std::string_view history_csv_header() { return kHistoryHeaderLine; }

void append_states_csv_row(std::string& out, const StateRecord& r) {
  fmt::format_to(std::back_inserter(out),
                 "{:.6f},{},{},{:.9f},{:.9f},{:.9f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},"
                 "{:.9f},{:.9f},{:.9f},{:.6f},{},{},{}\n",
                 r.t_s, r.step_time_us, r.aligned ? 1 : 0, r.roll_deg, r.pitch_deg, r.yaw_deg,
                 r.bias_deg_h[0], r.bias_deg_h[1], r.bias_deg_h[2], r.bias_sigma_deg_h[0],
                 r.bias_sigma_deg_h[1], r.bias_sigma_deg_h[2], r.attitude_sigma_deg[0],
                 r.attitude_sigma_deg[1], r.attitude_sigma_deg[2], r.nis, r.fused, r.gated,
                 r.recorded_fused ? 1 : 0);
}

void append_history_csv_row(std::string& out, const StateRecord& r) {
  fmt::format_to(std::back_inserter(out),
                 "{:.6f},{:.9f},{:.9f},{:.9f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{}\n", r.t_s,
                 r.roll_deg, r.pitch_deg, r.yaw_deg, r.bias_deg_h[0], r.bias_deg_h[1],
                 r.bias_deg_h[2], r.bias_sigma_deg_h[1], r.bias_sigma_deg_h[2], r.aligned ? 1 : 0);
}

bool HistorySampler::take(const StateRecord& r) {
  if (r.t_s + 1e-9 < next_) {
    return false;
  }
  // The next row is due at the first multiple of the interval after this one: added one
  // interval at a time, as the golden files were written, while that takes a few steps;
  // after a hole in the steps, or with an interval too small to move `next` by addition
  // (1e-300), computed (no loop runs for ever).
  int n = 0;
  while (next_ <= r.t_s + 1e-9 && n++ < 16) {
    next_ += interval_s_;
  }
  if (next_ <= r.t_s + 1e-9) {
    const double grid = (std::floor((r.t_s + 1e-9) / interval_s_) + 1.0) * interval_s_;
    next_ =
        std::isfinite(grid) && grid > r.t_s + 1e-9 ? grid : std::nextafter(r.t_s + 1e-9, HUGE_VAL);
  }
  return true;
}

std::string states_csv(const std::vector<StateRecord>& states) {
  std::string s(states_csv_header());
  for (const StateRecord& r : states) {
    append_states_csv_row(s, r);
  }
  return s;
}

std::string history_csv(const std::vector<StateRecord>& states, double interval_s) {
  std::string s(history_csv_header());
  HistorySampler sampler(interval_s);
  for (const StateRecord& r : states) {
    if (sampler.take(r)) {
      append_history_csv_row(s, r);
    }
  }
  return s;
}

HistoryComparer::HistoryComparer(std::string golden_csv, const HistoryTolerance& tolerance)
    : golden_(std::move(golden_csv)), tolerance_(tolerance) {
  lines_ = lines_of(golden_);
  if (lines_.empty() || lines_.front() != kHistoryHeader) {
    diff_.message =
        "the golden file is not a state history (its first line is not the header: "
        "regenerate it, docs/tools/replay.md)";
    done_ = true;
    golden_ok_ = false;
  }
}

void HistoryComparer::row(std::string_view actual_row) {
  const std::size_t i = ++rows_;  // its line index (the header is line 0)
  if (done_ || i >= lines_.size()) {
    return;
  }
  static const std::vector<std::string_view> names = split(kHistoryHeader, ',');
  const std::vector<std::string_view> gf = split(lines_[i], ',');
  const std::vector<std::string_view> af = split(actual_row, ',');
  if (gf.size() != kColumns || af.size() != kColumns) {
    diff_.message = fmt::format("golden line {}: {} fields, the replay {} (expected {})", i + 1,
                                gf.size(), af.size(), kColumns);
    done_ = true;
    return;
  }
  double t = 0.0;
  for (std::size_t c = 0; c < kColumns; ++c) {
    double gv = 0.0;
    double av = 0.0;
    if (!parse(gf[c], gv) || !parse(af[c], av)) {
      diff_.message = fmt::format("line {}, {}: not a number (golden '{}', replay '{}')", i + 1,
                                  names[c], gf[c], af[c]);
      done_ = true;
      return;
    }
    if (c == 0) {
      t = gv;
    }
    const double limit = kKind[c] == 0   ? 1e-6
                         : kKind[c] == 1 ? tolerance_.angle_deg
                         : kKind[c] == 2 ? tolerance_.bias_deg_h
                                         : 0.0;
    if (std::abs(gv - av) > limit) {
      diff_.message = fmt::format(
          "first difference at t = {:.3f} s (line {}): {} is {} in the replay, {} in the "
          "golden file (difference {:.3g}, tolerance {:.3g})",
          t, i + 1, names[c], af[c], gf[c], av - gv, limit);
      done_ = true;
      return;
    }
  }
  ++diff_.rows_compared;
}

HistoryDiff HistoryComparer::finish() const {
  HistoryDiff d = diff_;
  if (done_) {
    return d;
  }
  if (lines_.size() != rows_ + 1) {
    d.message = fmt::format("the golden file has {} rows, the replay {} (all {} in both agree)",
                            lines_.size() - 1, rows_, d.rows_compared);
    return d;
  }
  d.same = true;
  return d;
}

HistoryDiff compare_history(std::string_view golden_csv, std::string_view actual_csv,
                            const HistoryTolerance& tol) {
  HistoryComparer c{std::string(golden_csv), tol};
  if (!c.golden_is_history()) {
    return c.finish();
  }
  const std::vector<std::string_view> a = lines_of(actual_csv);
  if (a.empty() || a.front() != kHistoryHeader) {
    HistoryDiff d;
    d.message = "the replay's history has no header";
    return d;
  }
  for (std::size_t i = 1; i < a.size(); ++i) {
    c.row(a[i]);
  }
  return c.finish();
}

}  // namespace gimbal::replay
