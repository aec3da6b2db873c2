#include "tune_capture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <optional>

#include "gimbal/capture/reader.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/drivers/can/tune_messages.hpp"

namespace gimbal::tunecli {

namespace can = drivers::can;

const char* to_string(TuneAxisName a) {
  return a == TuneAxisName::kAzimuth ? "azimuth" : "elevation";
}

std::optional<std::uint64_t> frames_lost_between(std::uint8_t last, std::uint8_t now,
                                                 std::uint64_t bad_since) {
  const std::uint32_t d = (std::uint32_t{now} + can::kCounterModulo - last) % can::kCounterModulo;
  if (d == 0) {
    return std::nullopt;
  }
  // More lost in a row than the counter shows: the bad frames say how many at least.
  std::uint64_t lost = d - 1U;
  while (lost < bad_since) {
    lost += can::kCounterModulo;
  }
  return lost;
}

namespace {

/// One axis's run being gathered.
struct OpenRun {
  TuneSeries series;
  std::uint64_t last_us = 0;
  std::uint8_t last_counter = 0;
  std::uint64_t pending_lost = 0;  ///< bad frames since the last good one
  double grid_offset_s = 0.0;      ///< with a sample period: where the run's grid is in time
};

/// A frame within this many periods of its grid time is on time.
constexpr double kOnTimePeriods = 2.0;

void append(TuneSeries& s, const can::TuneSample& m) {
  s.excitation_N_m.push_back(m.excitation_N_m);
  s.torque_N_m.push_back(m.torque_N_m);
  s.gyro_rate_rad_s.push_back(m.gyro_rate_rad_s);
  s.joint_rate_rad_s.push_back(m.joint_rate_rad_s);
}

/// n samples between the last one of each series and m, on straight lines.
void fill_between(TuneSeries& s, const can::TuneSample& m, std::uint64_t n) {
  const double a[] = {s.excitation_N_m.back(), s.torque_N_m.back(), s.gyro_rate_rad_s.back(),
                      s.joint_rate_rad_s.back()};
  const double b[] = {m.excitation_N_m, m.torque_N_m, m.gyro_rate_rad_s, m.joint_rate_rad_s};
  for (std::uint64_t k = 1; k <= n; ++k) {
    const double w = static_cast<double>(k) / static_cast<double>(n + 1);
    s.excitation_N_m.push_back(a[0] + w * (b[0] - a[0]));
    s.torque_N_m.push_back(a[1] + w * (b[1] - a[1]));
    s.gyro_rate_rad_s.push_back(a[2] + w * (b[2] - a[2]));
    s.joint_rate_rad_s.push_back(a[3] + w * (b[3] - a[3]));
  }
  s.lost += n;
}

class Gatherer {
 public:
  explicit Gatherer(const TuneCaptureOptions& o) : options_(o) {}

  void frame(TuneAxisName axis, std::uint64_t time_us, const can::Payload& p, bool good,
             const can::TuneSample& m) {
    std::optional<OpenRun>& open = open_[static_cast<std::size_t>(axis)];
    // The capture's reader refuses lines whose time goes backwards; 0 if one got here.
    const double gap_s =
        open && time_us > open->last_us ? static_cast<double>(time_us - open->last_us) * 1e-6 : 0.0;
    if (open && gap_s > options_.max_gap_s) {
      close(axis);
    }
    if (!good) {
      if (open) {
        ++open->series.bad_frames;
        ++open->pending_lost;
      }
      return;
    }
    const std::uint8_t counter = can::e2e_p11_counter(p);
    if (!open) {
      open.emplace();
      open->series.axis = axis;
      open->series.start_s = static_cast<double>(time_us) * 1e-6;
      append(open->series, m);
    } else {
      std::optional<std::uint64_t> lost =
          frames_lost_between(open->last_counter, counter, open->pending_lost);
      if (!lost) {
        ++open->series.duplicates;
        return;
      }
      *lost += wraps_hidden(*open, time_us, *lost);
      if (*lost > 0) {
        fill_between(open->series, m, *lost);
      }
      append(open->series, m);
    }
    track_grid(*open, time_us);
    open->last_us = time_us;
    open->last_counter = counter;
    open->pending_lost = 0;
    open->series.end_s = static_cast<double>(time_us) * 1e-6;
  }

  /// Multiples of the counter's modulus hidden in a gap that the counters show as `lost`:
  /// the k >= 0 that puts the frame on time on the run's grid (its stamp within
  /// kOnTimePeriods of the grid time), or 0 when none does (a late frame: the firmware sends a
  /// late tick's frame when it runs, and the ticks it then skips come after it; the next frame
  /// on time gets them). Self-correcting: one late frame misplaces itself at most.
  [[nodiscard]] std::uint64_t wraps_hidden(const OpenRun& run, std::uint64_t time_us,
                                           std::uint64_t lost) const {
    if (!(options_.sample_period_s > 0.0)) {
      return 0;
    }
    const double period = options_.sample_period_s;
    const double base = static_cast<double>(run.series.size() + lost);  // its index, k = 0
    const double t = static_cast<double>(time_us) * 1e-6;
    const double max_k = options_.max_gap_s / period / can::kCounterModulo + 1.0;
    for (double k = 0.0; k <= max_k; k += 1.0) {
      const double delay = t - run.grid_offset_s - (base + k * can::kCounterModulo) * period;
      if (std::abs(delay) <= kOnTimePeriods * period) {
        return static_cast<std::uint64_t>(k) * can::kCounterModulo;
      }
    }
    return 0;
  }

  /// The grid's offset (a sample's time minus its index times the period): the least-delayed
  /// frame's, rising at most 1e-3 periods a frame (a logger's clock drifts against the board's).
  void track_grid(OpenRun& run, std::uint64_t time_us) const {
    const double off = static_cast<double>(time_us) * 1e-6 -
                       static_cast<double>(run.series.size() - 1U) * options_.sample_period_s;
    run.grid_offset_s = run.series.size() == 1U
                            ? off
                            : std::min(off, run.grid_offset_s + 1e-3 * options_.sample_period_s);
  }

  void close(TuneAxisName axis) {
    std::optional<OpenRun>& open = open_[static_cast<std::size_t>(axis)];
    if (open && open->series.size() >= options_.min_samples) {
      runs_.push_back(std::move(open->series));
    }
    open.reset();
  }

  std::vector<TuneSeries> finish() {
    close(TuneAxisName::kAzimuth);
    close(TuneAxisName::kElevation);
    std::stable_sort(runs_.begin(), runs_.end(), [](const TuneSeries& a, const TuneSeries& b) {
      return a.start_s < b.start_s;
    });
    return std::move(runs_);
  }

 private:
  TuneCaptureOptions options_;
  std::array<std::optional<OpenRun>, 2> open_{};
  std::vector<TuneSeries> runs_;
};

}  // namespace

std::expected<TuneCapture, std::string> read_tune_capture(std::istream& in,
                                                          const TuneCaptureOptions& o) {
  if (!(o.max_gap_s > 0.0) || o.min_samples < 2 || !(o.sample_period_s >= 0.0) ||
      !std::isfinite(o.sample_period_s)) {
    return std::unexpected(
        "tune capture: max_gap_s must be > 0, min_samples >= 2 and sample_period_s finite, >= 0");
  }
  capture::CaptureReader reader(in);
  Gatherer g(o);
  TuneCapture out;
  while (auto line = reader.next_data_frame()) {
    const capture::CaptureFrame& f = line->frame;
    ++out.frames;
    if (f.extended || f.fd || (f.id != can::TuneSampleAz::kId && f.id != can::TuneSampleEl::kId)) {
      continue;
    }
    ++out.sample_frames;
    const TuneAxisName axis =
        f.id == can::TuneSampleAz::kId ? TuneAxisName::kAzimuth : TuneAxisName::kElevation;
    can::Payload p{};
    std::copy_n(f.data.begin(), p.size(), p.begin());
    can::TuneSample m;
    const bool good = f.dlc == can::kFrameDlc &&
                      can::check_e2e_crc(static_cast<std::uint16_t>(f.id), p) &&
                      can::unpack(p, m) == can::DecodeStatus::kOk;
    g.frame(axis, f.time_us, p, good, m);
  }
  out.rejected_lines = reader.stats().rejected();
  out.runs = g.finish();
  if (out.runs.empty()) {
    return std::unexpected(fmt::format(
        "no tuning run in the capture: {} data frames, {} of them GMB_TuneSampleAz/El (0x190, "
        "0x191), none in a run of {} samples or more. Record the bus while a run goes (start "
        "one with GMB_CmdTune; docs/tuning.md)",
        out.frames, out.sample_frames, o.min_samples));
  }
  return out;
}

std::expected<TuneCapture, std::string> read_tune_capture_file(const std::string& path,
                                                               const TuneCaptureOptions& o) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::unexpected(fmt::format("{}: cannot be opened", path));
  }
  auto c = read_tune_capture(in, o);
  if (!c) {
    return std::unexpected(fmt::format("{}: {}", path, c.error()));
  }
  return c;
}

}  // namespace gimbal::tunecli
