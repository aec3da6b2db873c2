// An accuracy specification: its validation and its verdict on a report (accuracy.hpp).
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <utility>

#include "gimbal/tune/accuracy.hpp"

namespace gimbal::tune {

namespace {

constexpr double kAccuracySpecNaN = std::numeric_limits<double>::quiet_NaN();

Verdict accuracy_combine(Verdict overall, Verdict item) {
  if (overall == Verdict::fail || item == Verdict::fail) {
    return Verdict::fail;
  }
  if (overall == Verdict::not_measurable || item == Verdict::not_measurable) {
    return Verdict::not_measurable;
  }
  return Verdict::pass;
}

JitterCheck accuracy_check_jitter(const JitterLimit& limit, const BandJitter& j,
                                  double resolution_hz) {
  JitterCheck c;
  c.band = limit.band;
  c.limit_urad = limit.max_rms_urad;
  c.bins = j.bins;
  if (!j.measurable) {
    c.measured_urad = kAccuracySpecNaN;
    c.verdict = Verdict::not_measurable;
    c.note = fmt::format("{} bin(s) of {} Hz in [{}, {}) Hz: at least 2 needed", j.bins,
                         resolution_hz, limit.band.f_lo_hz, limit.band.f_hi_hz);
    return c;
  }
  c.measured_urad = j.rms_urad;
  c.pass = j.rms_urad <= limit.max_rms_urad;
  c.verdict = c.pass ? Verdict::pass : Verdict::fail;
  return c;
}

RejectionCheck accuracy_check_rejection(const RejectionLimit& limit,
                                        const std::optional<RejectionReport>& r) {
  RejectionCheck c;
  c.frequency_hz = limit.frequency_hz;
  c.limit_db = limit.min_rejection_db;
  c.measured_db = kAccuracySpecNaN;
  if (!r) {
    c.note = "no base-motion rate given";
    return c;
  }
  const RejectionAt at = rejection_at(*r, limit.frequency_hz);
  if (!at.measurable) {
    c.note = r->frequency_hz.empty()
                 ? std::string("no bins")
                 : fmt::format("no response at {} Hz (bins {} .. {} Hz)", limit.frequency_hz,
                               r->frequency_hz.front(), r->frequency_hz.back());
    return c;
  }
  c.measured_db = -at.response_db;
  c.upper_bound = at.upper_bound;
  c.pass = c.measured_db >= limit.min_rejection_db;
  c.verdict = c.pass ? Verdict::pass : Verdict::fail;
  if (at.upper_bound) {
    c.note = fmt::format("coherence below {}: from the PSD ratio, a lower bound of the rejection",
                         r->min_coherence);
  }
  return c;
}

}  // namespace

std::string_view to_string(Verdict v) {
  switch (v) {
    case Verdict::pass:
      return "pass";
    case Verdict::fail:
      return "fail";
    case Verdict::not_measurable:
      return "not measurable";
  }
  return "not measurable";
}

std::expected<void, std::string> AccuracySpec::validate(double fs_hz) const {
  if (!std::isfinite(fs_hz) || fs_hz <= 0.0) {
    return std::unexpected(fmt::format("sample rate must be finite and > 0 (got {} Hz)", fs_hz));
  }
  if (jitter.empty() && rejection.empty()) {
    return std::unexpected(std::string("the specification has no items"));
  }
  std::vector<JitterBand> bands;
  bands.reserve(jitter.size());
  for (const JitterLimit& j : jitter) {
    bands.push_back(j.band);
  }
  if (auto ok = validate_bands(bands, fs_hz, "jitter"); !ok) {
    return ok;
  }
  for (std::size_t i = 0; i < jitter.size(); ++i) {
    const double m = jitter[i].max_rms_urad;
    if (!std::isfinite(m) || m <= 0.0) {
      return std::unexpected(
          fmt::format("jitter[{}]: max_rms_urad must be finite and > 0 (got {})", i, m));
    }
  }
  for (std::size_t i = 0; i < rejection.size(); ++i) {
    const RejectionLimit& r = rejection[i];
    if (!std::isfinite(r.frequency_hz) || r.frequency_hz <= 0.0) {
      return std::unexpected(fmt::format(
          "rejection[{}]: frequency_hz must be finite and > 0 (got {})", i, r.frequency_hz));
    }
    if (r.frequency_hz > 0.5 * fs_hz) {
      return std::unexpected(
          fmt::format("rejection[{}]: {} Hz is above the Nyquist frequency ({} Hz)", i,
                      r.frequency_hz, 0.5 * fs_hz));
    }
    if (i > 0 && r.frequency_hz <= rejection[i - 1].frequency_hz) {
      return std::unexpected(fmt::format(
          "rejection[{}]: {} Hz is not above rejection[{}] ({} Hz) (frequencies must be strictly "
          "increasing)",
          i, r.frequency_hz, i - 1, rejection[i - 1].frequency_hz));
    }
    if (!std::isfinite(r.min_rejection_db) || r.min_rejection_db <= 0.0) {
      return std::unexpected(
          fmt::format("rejection[{}]: min_rejection_db must be finite and > 0 (got {})", i,
                      r.min_rejection_db));
    }
  }
  return {};
}

std::expected<AccuracyEvaluation, std::string> evaluate_accuracy(const AccuracySpec& spec,
                                                                 const AccuracyReport& r) {
  if (auto ok = spec.validate(r.jitter.sample_rate_hz); !ok) {
    return std::unexpected(ok.error());
  }
  AccuracyEvaluation e;
  e.overall = Verdict::pass;
  e.jitter.reserve(spec.jitter.size());
  for (const JitterLimit& limit : spec.jitter) {
    auto j = band_jitter(r.jitter, limit.band);
    if (!j) {
      return std::unexpected(j.error());
    }
    JitterCheck c = accuracy_check_jitter(limit, *j, r.jitter.resolution_hz);
    e.overall = accuracy_combine(e.overall, c.verdict);
    e.jitter.push_back(std::move(c));
  }
  e.rejection.reserve(spec.rejection.size());
  for (const RejectionLimit& limit : spec.rejection) {
    RejectionCheck c = accuracy_check_rejection(limit, r.rejection);
    e.overall = accuracy_combine(e.overall, c.verdict);
    e.rejection.push_back(std::move(c));
  }
  e.pass = e.overall == Verdict::pass;
  return e;
}

}  // namespace gimbal::tune
