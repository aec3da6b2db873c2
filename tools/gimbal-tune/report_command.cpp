#include "report_command.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <string_view>

#include "gimbal/capture/reader.hpp"
#include "gimbal/config/range.hpp"
#include "gimbal/config/toml_reader.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "identify_json.hpp"
#include "tune_capture.hpp"

namespace gimbal::tunecli {

namespace can = drivers::can;

namespace {

constexpr double kReportMaxLostFraction = 0.01;
constexpr std::size_t kReportMaxSpecItems = 64;

template <class M>
bool decode_frame(const capture::CaptureFrame& f, M& m) {
  can::Payload p{};
  std::copy_n(f.data.begin(), p.size(), p.begin());
  return f.dlc == can::kFrameDlc && !f.extended && !f.fd && f.id == M::kId &&
         can::check_e2e_crc(M::kId, p) && can::unpack(p, m) == can::DecodeStatus::kOk;
}

void push_step(ReportSeries& s, double q, double r, double bq, double br) {
  s.sight_q_rad_s.push_back(q);
  s.sight_r_rad_s.push_back(r);
  s.base_q_rad_s.push_back(bq);
  s.base_r_rad_s.push_back(br);
}

std::vector<tune::JitterBand> report_bands(const std::optional<tune::AccuracySpec>& spec,
                                           double fs_hz) {
  std::vector<tune::JitterBand> bands;
  if (spec && !spec->jitter.empty()) {
    for (const tune::JitterLimit& l : spec->jitter) {
      bands.push_back(l.band);
    }
    return bands;
  }
  for (const tune::JitterBand& b : {tune::JitterBand{1.0, 10.0}, tune::JitterBand{10.0, 100.0}}) {
    if (b.f_lo_hz < fs_hz / 2.0) {
      bands.push_back({b.f_lo_hz, std::min(b.f_hi_hz, fs_hz / 2.0)});
    }
  }
  return bands;
}

}  // namespace

std::expected<ReportSeries, std::string> read_report_series(std::istream& in,
                                                            double estimator_rate_hz) {
  if (!std::isfinite(estimator_rate_hz) || !(estimator_rate_hz > 0.0)) {
    return std::unexpected("the estimator rate must be finite and > 0");
  }
  ReportSeries s;
  s.sample_rate_hz = estimator_rate_hz;
  const double dt_s = 1.0 / estimator_rate_hz;
  capture::CaptureReader reader(in);
  double base_q = 0.0;
  double base_r = 0.0;
  std::optional<std::uint8_t> last_counter;
  std::uint64_t pending_bad = 0;
  std::size_t first_with_base = 0;  ///< the steps before the INS's first rates have no base
  while (auto line = reader.next_data_frame()) {
    const capture::CaptureFrame& f = line->frame;
    if (can::InsRates1 r1; f.id == can::InsRates1::kId && decode_frame(f, r1)) {
      base_q = r1.q_rad_s;
      if (!s.have_base) {
        s.have_base = true;
        first_with_base = s.sight_q_rad_s.size();
      }
      continue;
    }
    if (can::InsRates2 r2; f.id == can::InsRates2::kId && decode_frame(f, r2)) {
      base_r = r2.r_rad_s;
      continue;
    }
    if (f.id != can::EstDtg::kId) {
      continue;
    }
    can::EstDtg d;
    if (!decode_frame(f, d)) {
      ++s.bad_frames;
      ++pending_bad;
      continue;
    }
    can::Payload p{};
    std::copy_n(f.data.begin(), p.size(), p.begin());
    const std::uint8_t counter = can::e2e_p11_counter(p);
    const double q = d.dtheta_q_rad / dt_s;
    const double r = d.dtheta_r_rad / dt_s;
    if (last_counter) {
      const std::optional<std::uint64_t> lost_steps =
          frames_lost_between(*last_counter, counter, pending_bad);
      if (!lost_steps) {
        continue;  // a repeat
      }
      const std::uint64_t lost = *lost_steps;
      const double q0 = s.sight_q_rad_s.back();
      const double r0 = s.sight_r_rad_s.back();
      for (std::uint64_t k = 1; k <= lost; ++k) {
        const double w = static_cast<double>(k) / static_cast<double>(lost + 1);
        push_step(s, q0 + w * (q - q0), r0 + w * (r - r0), base_q, base_r);
      }
      s.lost_steps += lost;
    }
    push_step(s, q, r, base_q, base_r);
    last_counter = counter;
    pending_bad = 0;
  }
  if (s.have_base && first_with_base > 0) {
    for (std::vector<double>* v :
         {&s.sight_q_rad_s, &s.sight_r_rad_s, &s.base_q_rad_s, &s.base_r_rad_s}) {
      v->erase(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(first_with_base));
    }
  }
  if (s.sight_q_rad_s.empty()) {
    return std::unexpected(
        "no GMB_EstDtg frame (0x180) in the capture: record the gimbal's bus with its estimator "
        "inputs on ([firmware] publish_estimator_inputs = true, the default)");
  }
  const double lost_fraction =
      static_cast<double>(s.lost_steps) / static_cast<double>(s.sight_q_rad_s.size());
  if (lost_fraction > kReportMaxLostFraction) {
    return std::unexpected(fmt::format("{} of {} estimator steps lost ({:.2f} % > 1 %)",
                                       s.lost_steps, s.sight_q_rad_s.size(),
                                       100.0 * lost_fraction));
  }
  return s;
}

std::expected<std::optional<tune::AccuracySpec>, std::string> read_accuracy_spec(
    std::span<const std::string> config_paths) {
  std::optional<tune::AccuracySpec> spec;
  for (const std::string& path : config_paths) {
    auto text = config::read_config_text(path);
    if (!text) {
      return std::unexpected(text.error());
    }
    auto root = config::parse_document(*text, path);
    if (!root) {
      return std::unexpected(root.error());
    }
    if (root->get("accuracy") == nullptr) {
      continue;
    }
    tune::AccuracySpec s;
    config::TomlReader r(*root);
    r.section("accuracy", [&] {
      r.table_array("jitter", s.jitter, kReportMaxSpecItems, [](config::TomlReader& e, auto& l) {
        e.number_in("f_lo_hz", l.band.f_lo_hz, 1.0, config::kPositive);
        e.number_in("f_hi_hz", l.band.f_hi_hz, 1.0, config::kPositive);
        e.number_in("max_rms_urad", l.max_rms_urad, 1.0, config::kPositive);
      });
      r.table_array("rejection", s.rejection, kReportMaxSpecItems,
                    [](config::TomlReader& e, auto& l) {
                      e.number_in("frequency_hz", l.frequency_hz, 1.0, config::kPositive);
                      e.number_in("min_rejection_db", l.min_rejection_db, 1.0, config::kPositive);
                    });
    });
    std::vector<std::string_view> others;
    for (const auto& [key, node] : *root) {
      if (key.str() != "accuracy") {
        others.push_back(key.str());
      }
    }
    r.leave(others);
    r.finish();
    if (!r.ok()) {
      return std::unexpected(r.report());
    }
    spec = std::move(s);
  }
  return spec;
}

std::expected<ReportSeries, std::string> read_truth_rates(std::istream& in, double inner_rate_hz) {
  // The header gimbal-sim writes (platform/sim/closed_loop's kInnerTruthCsvHeader; the
  // command-line test runs the two together).
  constexpr std::string_view kHeader =
      "t_s,sight_el_rad_s,sight_az_rad_s,base_el_rad_s,base_az_rad_s";
  constexpr std::size_t kMaxRows = 100'000'000;  // 14 h at 2 kHz
  if (!(inner_rate_hz > 0.0) || !std::isfinite(inner_rate_hz)) {
    return std::unexpected("truth rates: the inner rate must be finite and > 0");
  }
  ReportSeries s;
  s.sample_rate_hz = inner_rate_hz;
  s.have_base = true;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    if (line_no == 1) {
      if (line != kHeader) {
        return std::unexpected(fmt::format(
            "line 1: not a gimbal-sim --truth-rates file (the header must be \"{}\")", kHeader));
      }
      continue;
    }
    if (line.empty()) {
      continue;
    }
    std::array<double, 5> v{};
    std::size_t at = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t end = line.find(',', at);
      const std::string field =
          line.substr(at, end == std::string::npos ? std::string::npos : end - at);
      char* stop = nullptr;
      v[i] = std::strtod(field.c_str(), &stop);
      const bool last = i + 1 == v.size();
      if (field.empty() || stop != field.c_str() + field.size() || !std::isfinite(v[i]) ||
          (last ? end != std::string::npos : end == std::string::npos)) {
        return std::unexpected(
            fmt::format("line {}: want five finite numbers separated by commas", line_no));
      }
      at = end + 1;
    }
    const double want_t = static_cast<double>(s.sight_q_rad_s.size()) / inner_rate_hz;
    if (!(std::abs(v[0] - want_t) <= 1.5e-6)) {
      return std::unexpected(fmt::format(
          "line {}: t_s {} is not row {} at the config's inner rate {} Hz (t_s {:.6f}): give the "
          "config the simulation ran with",
          line_no, v[0], s.sight_q_rad_s.size(), inner_rate_hz, want_t));
    }
    if (s.sight_q_rad_s.size() >= kMaxRows) {
      return std::unexpected(fmt::format("line {}: more than {} rows", line_no, kMaxRows));
    }
    s.sight_q_rad_s.push_back(v[1]);
    s.sight_r_rad_s.push_back(v[2]);
    s.base_q_rad_s.push_back(v[3]);
    s.base_r_rad_s.push_back(v[4]);
  }
  if (line_no == 0) {
    return std::unexpected("an empty file");
  }
  return s;
}

std::expected<void, std::string> drop_start(ReportSeries& s, double from_s) {
  const double n = std::round(from_s * s.sample_rate_hz);
  if (!(n >= 0.0) || n >= static_cast<double>(s.sight_q_rad_s.size())) {
    return std::unexpected(
        fmt::format("--from-s {} leaves nothing of the record's {:.1f} s", from_s,
                    static_cast<double>(s.sight_q_rad_s.size()) / s.sample_rate_hz));
  }
  const auto k = static_cast<std::ptrdiff_t>(n);
  for (std::vector<double>* v :
       {&s.sight_q_rad_s, &s.sight_r_rad_s, &s.base_q_rad_s, &s.base_r_rad_s}) {
    if (static_cast<std::ptrdiff_t>(v->size()) >= k) {
      v->erase(v->begin(), v->begin() + k);
    }
  }
  return {};
}

std::expected<std::vector<AxisAccuracy>, std::string> report_accuracy(
    const ReportSeries& s, const std::optional<tune::AccuracySpec>& spec) {
  if (spec) {
    if (auto ok = spec->validate(s.sample_rate_hz); !ok) {
      return std::unexpected("accuracy: " + ok.error());
    }
  }
  tune::AccuracyOptions o;
  o.bands = report_bands(spec, s.sample_rate_hz);
  // Segments of at least 10.24 s (2048 at the estimator's 200 Hz, 32768 at the inner 2 kHz):
  // bins of 0.1 Hz or finer, several averages in a minute.
  o.welch.segment = std::size_t{1} << static_cast<unsigned>(std::clamp(
                        std::ceil(std::log2(10.24 * s.sample_rate_hz) - 1e-9), 6.0, 22.0));
  while (o.welch.segment > 64 && o.welch.segment > s.sight_q_rad_s.size() / 4) {
    o.welch.segment /= 2;
  }
  std::vector<AxisAccuracy> out;
  const std::array<
      std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>>, 2>
      axes = {{{"azimuth", {&s.sight_r_rad_s, &s.base_r_rad_s}},
               {"elevation", {&s.sight_q_rad_s, &s.base_q_rad_s}}}};
  for (const auto& [name, series] : axes) {
    const std::vector<double> none;
    auto r = tune::measure_accuracy(*series.first, s.have_base ? *series.second : none,
                                    s.sample_rate_hz, o);
    if (!r) {
      return std::unexpected(fmt::format("{}: {}", name, r.error()));
    }
    AxisAccuracy a{.axis = name, .report = std::move(*r), .evaluation = std::nullopt};
    if (spec) {
      auto e = tune::evaluate_accuracy(*spec, a.report);
      if (!e) {
        return std::unexpected(fmt::format("{}: {}", name, e.error()));
      }
      a.evaluation = std::move(*e);
    }
    out.push_back(std::move(a));
  }
  return out;
}

std::string describe(const std::vector<AxisAccuracy>& axes) {
  std::string s;
  for (const AxisAccuracy& a : axes) {
    const tune::JitterReport& j = a.report.jitter;
    s += fmt::format("{}: {:.1f} s at {:.0f} Hz, mean rate {:.1f} urad/s (drift, not jitter)\n",
                     a.axis, j.duration_s, j.sample_rate_hz, j.mean_rate_urad_s);
    for (const tune::BandJitter& b : j.bands) {
      s += fmt::format("  jitter {:g}..{:g} Hz: {} urad RMS\n", b.band.f_lo_hz, b.band.f_hi_hz,
                       b.measurable ? fmt::format("{:.2f}", b.rms_urad) : "not measurable");
    }
    if (a.evaluation) {
      for (const tune::JitterCheck& c : a.evaluation->jitter) {
        s += fmt::format("  spec jitter {:g}..{:g} Hz <= {:g} urad: {:.2f}, {}\n", c.band.f_lo_hz,
                         c.band.f_hi_hz, c.limit_urad, c.measured_urad, tune::to_string(c.verdict));
      }
      for (const tune::RejectionCheck& c : a.evaluation->rejection) {
        s += fmt::format("  spec rejection at {:g} Hz >= {:g} dB: {:.1f} dB{}, {}\n",
                         c.frequency_hz, c.limit_db, c.measured_db,
                         c.upper_bound ? " (a bound)" : "", tune::to_string(c.verdict));
      }
      s += fmt::format("  verdict: {}\n", tune::to_string(a.evaluation->overall));
    }
  }
  return s;
}

nlohmann::json to_json(const std::vector<AxisAccuracy>& axes) {
  nlohmann::json out = nlohmann::json::array();
  for (const AxisAccuracy& a : axes) {
    const tune::JitterReport& j = a.report.jitter;
    nlohmann::json bands = nlohmann::json::array();
    for (const tune::BandJitter& b : j.bands) {
      bands.push_back({{"f_lo_hz", b.band.f_lo_hz},
                       {"f_hi_hz", b.band.f_hi_hz},
                       {"rms_urad", finite_or_null(b.rms_urad)},
                       {"measurable", b.measurable}});
    }
    nlohmann::json axis = {{"axis", a.axis},
                           {"sample_rate_hz", j.sample_rate_hz},
                           {"duration_s", j.duration_s},
                           {"mean_rate_urad_s", j.mean_rate_urad_s},
                           {"bands", bands},
                           {"total_rms_urad", finite_or_null(j.total_rms_urad)}};
    if (a.report.rejection) {
      const tune::RejectionReport& r = *a.report.rejection;
      nlohmann::json db = nlohmann::json::array();
      for (double x : r.reported_db) {
        db.push_back(finite_or_null(x));
      }
      axis["rejection"] = {
          {"frequency_hz", r.frequency_hz}, {"response_db", db}, {"coherence", r.coherence}};
    }
    if (a.evaluation) {
      nlohmann::json checks = nlohmann::json::array();
      for (const tune::JitterCheck& c : a.evaluation->jitter) {
        checks.push_back({{"kind", "jitter"},
                          {"f_lo_hz", c.band.f_lo_hz},
                          {"f_hi_hz", c.band.f_hi_hz},
                          {"measured_urad", finite_or_null(c.measured_urad)},
                          {"limit_urad", c.limit_urad},
                          {"verdict", tune::to_string(c.verdict)},
                          {"note", c.note}});
      }
      for (const tune::RejectionCheck& c : a.evaluation->rejection) {
        checks.push_back({{"kind", "rejection"},
                          {"frequency_hz", c.frequency_hz},
                          {"measured_db", finite_or_null(c.measured_db)},
                          {"limit_db", c.limit_db},
                          {"bound", c.upper_bound},
                          {"verdict", tune::to_string(c.verdict)},
                          {"note", c.note}});
      }
      axis["checks"] = checks;
      axis["verdict"] = tune::to_string(a.evaluation->overall);
    }
    out.push_back(axis);
  }
  return out;
}

}  // namespace gimbal::tunecli
